#include "blm/feasible_region.hpp"

#include <cmath>
#include <map>

namespace flexgrip::blm {

FeasibleRegion feasible_region(const ControlProblem& cp, double fa0, double fa1, int steps, double fe_max, double tolerance) {
  FeasibleRegion r;
  const int n = cp.constraint_count();
  std::map<int, FeasibleRegion::Bound> lines;
  std::map<int, double> walls;
  std::vector<double> last(static_cast<std::size_t>(n), 0.0);
  for (int k = 0; k <= steps; ++k) {
    const double fa = fa0 + (fa1 - fa0) * k / steps;
    for (int j = 0; j < n; ++j) {
      const double m0 = cp.margin(j, fa, 0.0), m1 = cp.margin(j, fa, 1.0);
      auto& before = last[static_cast<std::size_t>(j)];
      if (std::abs(m1 - m0) < 1e-12 && k > 0 && (m0 < 0.0) != (before < 0.0)) walls[j] = fa;
      before = m0;
      if (!(m1 < m0)) continue;  // only the constraints that cap f_e
      const double fe = -m0 / (m1 - m0);
      if (fe < 0.0 || fe > fe_max) continue;
      auto& line = lines[j];
      line.constraints = {j};
      line.fa.push_back(fa);
      line.fe.push_back(fe);
    }
    const double fe = cp.max_external_force(fa);
    if (fe >= 0.0) {
      r.fa.push_back(fa);
      r.fe.push_back(fe);
    }
  }
  for (auto& [j, line] : lines) {
    bool merged = false;
    for (auto& b : r.bounds) {
      if (b.fa != line.fa) continue;
      bool same = true;
      for (std::size_t i = 0; i < b.fe.size() && same; ++i) same = std::abs(b.fe[i] - line.fe[i]) <= tolerance;
      if (same) {
        b.constraints.push_back(j);
        merged = true;
        break;
      }
    }
    if (!merged) r.bounds.push_back(std::move(line));
  }
  for (const auto& [j, fa] : walls) {
    bool merged = false;
    for (auto& w : r.walls)
      if (std::abs(w.fa - fa) <= tolerance) {
        w.constraints.push_back(j);
        merged = true;
        break;
      }
    if (!merged) r.walls.push_back({{j}, fa});
  }
  return r;
}

}  // namespace flexgrip::blm
