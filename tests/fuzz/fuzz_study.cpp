// libFuzzer target for the study parser (scripts/run-fuzzer.sh, docs/reliability.md), fed each
// input both as TOML and as YAML (through its TOML translation). Any input must either parse or
// be rejected with std::invalid_argument carrying one line of text; a crash, a sanitizer report,
// another exception type or a multi-line message is a bug.
#include "study/study_file.hpp"
#include "study/yaml_study.hpp"
#include "tests/fuzz/fuzz_check.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

using flexgrip::fuzz::must_parse_or_reject;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  must_parse_or_reject([&] { (void)flexgrip::study::parse_study(text, "<fuzz>"); });
  must_parse_or_reject([&] { (void)flexgrip::study::parse_study_yaml(text, "<fuzz>.yaml"); });
  return 0;
}
