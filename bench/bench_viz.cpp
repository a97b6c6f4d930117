// Render benchmark: a 1600×1200 off-screen render of a 100k-element surface (docs/performance.md).
//   ./build/bench/bench_viz
#include "viz/renderer.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>

using namespace flexgrip;

int main() {
  // a torus of 2·n·m triangles with a field, edges on every element
  const int n = 250, m = 200;
  viz::SurfaceMesh s;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * std::numbers::pi * i / n, v = 2 * std::numbers::pi * j / m;
      const double r = 30.0 + 10.0 * std::cos(v);
      s.positions.push_back(
          {static_cast<float>(r * std::cos(u)), static_cast<float>(r * std::sin(u)), static_cast<float>(10.0 * std::sin(v))});
      s.field.push_back(static_cast<float>(std::sin(3 * u) * std::cos(v)));
    }
  auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      s.edges.push_back({id(i, j), id(i + 1, j)});
      s.edges.push_back({id(i, j), id(i, j + 1)});
    }
  viz::RenderOptions o;
  o.title = "benchmark torus";
  o.field_label = "field";
  double best = 1e9;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto img = viz::render_surface(s, o);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, t);
    if (rep == 0) fmt::print("{}x{} image\n", img.width, img.height);
  }
  fmt::print("render of {} triangles ({} edges), 1600x1200, 2x2 supersampling: {:.3f} s (best of 3)\n", s.triangles.size(), s.edges.size(),
             best);
}
