// libFuzzer target for the command line's lists: the first byte picks the parser (sensor ids as
// --sensors, readings as --readings on the default study, 12 lengths as --x, 3 forces as --u),
// the rest is the option's text. Each must parse or throw std::invalid_argument with one line;
// a parsed value must be finite.
#include "app/inputs.hpp"
#include "study/study_file.hpp"
#include "tests/fuzz/fuzz_check.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

void require_finite(double v) {
  if (!std::isfinite(v)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flexgrip::app;
  using namespace flexgrip::study;
  static const Study study = load_study("");
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  flexgrip::fuzz::must_parse_or_reject([&] {
    switch (data[0] % 4) {
      case 0:
        (void)parse_id_list(text, "--sensors");
        break;
      case 1:
        for (const auto& [id, v] : parse_readings(text, study)) require_finite(v);
        break;
      case 2:
        for (const double v : parse_value_list(text, Dimension::length, 12, "--x")) require_finite(v);
        break;
      default:
        for (const double v : parse_value_list(text, Dimension::force, 3, "--u")) require_finite(v);
        break;
    }
  });
  return 0;
}
