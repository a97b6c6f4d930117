// libFuzzer target for `flexgrip creep fit`: the CSV curve reader and both Prony fits on what it
// reads. Any bytes must give a fit or std::invalid_argument with one line; a fit must be finite.
// The first byte picks the terms per decade (1..4), as --per-decade does.
#include "fem/material/prony.hpp"
#include "study/input_file.hpp"
#include "tests/fuzz/fuzz_check.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

namespace {

void require_finite(const flexgrip::fem::PronyFit& f) {
  bool ok = std::isfinite(f.instantaneous) && std::isfinite(f.rms_residual) && std::isfinite(f.max_residual);
  for (const double t : f.series.times) ok = ok && std::isfinite(t);
  for (const double w : f.series.weights) ok = ok && std::isfinite(w);
  if (!ok) std::abort();  // a fit that "succeeds" with inf or NaN
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int per_decade = 1 + data[0] % 4;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  flexgrip::fuzz::must_parse_or_reject([&] {
    const auto c = flexgrip::study::parse_curve_csv(text, "<fuzz>.csv", "relaxation modulus");
    flexgrip::fuzz::must_parse_or_reject([&] { require_finite(flexgrip::fem::fit_relaxation(c.times, c.values, per_decade)); });
    flexgrip::fuzz::must_parse_or_reject([&] { require_finite(flexgrip::fem::fit_creep(c.times, c.values, per_decade)); });
  });
  return 0;
}
