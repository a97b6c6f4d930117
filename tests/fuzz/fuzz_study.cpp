// libFuzzer target for the study parser (scripts/run-fuzzer.sh, docs/reliability.md), fed each
// input both as TOML and as YAML (through its TOML translation). Any input must either parse or
// be rejected with std::invalid_argument carrying one line of text; a crash, a sanitizer report,
// another exception type or a multi-line message is a bug.
#include "app/study.hpp"
#include "app/yaml_study.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

namespace {

template <class Parse>
void must_parse_or_reject(Parse&& parse) {
  try {
    parse();
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    if (message.empty() || message.find('\n') != std::string::npos) std::abort();  // one clear line, always
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  must_parse_or_reject([&] { (void)flexgrip::app::parse_study(text, "<fuzz>"); });
  must_parse_or_reject([&] { (void)flexgrip::app::parse_study_yaml(text, "<fuzz>.yaml"); });
  return 0;
}
