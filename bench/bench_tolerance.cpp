// Printed instances of the thesis gripper under the sls-pa12-feature process (±0.3 mm on every
// leaf and height): wall time of `instances` × `objects` grasps with the interpolated hinge models
// (the default), the hinge solves they took, and the cost of one instance with every hinge
// re-solved instead. Figures go to docs/performance.md (target: 1 000 × 200 in ≤ 2 min on 2 cores).
//   ./build/bench/bench_tolerance [instances] [objects] [runs]
#include "study/study_file.hpp"
#include "study/tolerance.hpp"

#include <fmt/format.h>

#include <chrono>
#include <string>

using namespace flexgrip;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int instances = argc > 1 ? std::stoi(argv[1]) : 1000;
  const int objects = argc > 2 ? std::stoi(argv[2]) : 200;
  const int runs = argc > 3 ? std::stoi(argv[3]) : 3;
  study::Study s = study::parse_study(study::default_study_text(), "<default>");
  s.manufacturing = study::manufacturing_preset("sls-pa12-feature");
  study::ToleranceOptions o;
  o.instances = instances;
  o.objects = objects;
  for (int k = 0; k < runs; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = study::tolerance_study(s, o);
    fmt::print(
        "interpolated: {} instances x {} objects in {:.2f} s ({:.1f} ms per instance), {} hinge solves, P(held) {:.4f} [{:.4f}, {:.4f}]\n",
        instances, objects, seconds_since(t0), 1e3 * seconds_since(t0) / instances, r.hinge_solves, r.p_held, r.interval.lower,
        r.interval.upper);
  }
  o.hinge_model = study::PrintedHingeModel::solved;
  o.instances = std::min(instances, 40);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = study::tolerance_study(s, o);
  fmt::print("solved:       {} instances x {} objects in {:.2f} s ({:.1f} ms per instance), {} hinge solves\n", o.instances, objects,
             seconds_since(t0), 1e3 * seconds_since(t0) / o.instances, r.hinge_solves);
}
