// What a sweep case or an optimiser trial costs before any solve: its study made from the base
// study and the case's values, and the key its cache entry is named by. Two ways, on the thesis
// study and on the 42-sensor gauges gripper: the values written into the study's TOML and the text
// read again (StudyDocument, how cases were made before), and the values set on the struct and
// validated with the canonical study as the key (StudyVariation, how they are made now).
//   ./build/bench/bench_case_study [cases = 2000]
#include "study/study_document.hpp"
#include "study/study_file.hpp"
#include "study/study_keys.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

using namespace flexgrip;

namespace {

double per_case_us(int cases, const std::function<void(int)>& make) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < cases; ++i) make(i);
  return 1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / cases;
}

}  // namespace

int main(int argc, char** argv) {
  const int cases = argc > 1 ? std::atoi(argv[1]) : 2000;
  for (const std::string& path : {std::string(), std::string(FLEXGRIP_SOURCE_DIR) + "/examples/gauges.toml"}) {
    const std::string text = study::study_toml_text(path), source = study::study_source(path);
    const std::vector<study::StudyVariation::Value> keys{{"hinges[3].thickness", "mm"}, {"hinges[1].thickness", "mm"}};
    const study::Study base = study::parse_study(text, source);
    const study::StudyVariation variation(base, keys, "sweep.parameters");
    std::size_t sink = 0;
    auto values = [](int i) { return std::vector<double>{0.6 + 0.4 * (i % 97) / 97.0, 0.7 + 0.4 * (i % 89) / 89.0}; };
    const double document = per_case_us(cases, [&](int i) {
      study::StudyDocument doc(text, source);
      const auto v = values(i);
      for (std::size_t k = 0; k < keys.size(); ++k) doc.set(keys[k].key, v[k]);
      const std::string edited = doc.text(0);
      sink += study::parse_study(edited, source).hinges.size() + edited.size();
    });
    const double strukt = per_case_us(cases, [&](int i) {
      const study::Study s = variation.at(values(i));
      sink += study::canonical_study(s).size();
    });
    fmt::print("{}: a case's study and cache key, {} cases: through TOML {:.0f} µs, on the struct {:.0f} µs ({:.1f}×) [{}]\n",
               path.empty() ? "thesis study" : "examples/gauges.toml", cases, document, strukt, document / strukt, sink % 10);
  }
}
