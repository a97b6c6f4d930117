// libFuzzer target for the study parser (scripts/run-fuzzer.sh, docs/reliability.md).
// Any input must either parse or be rejected with std::invalid_argument carrying one line of
// text; a crash, a sanitizer report, another exception type or a multi-line message is a bug.
#include "app/study.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)flexgrip::app::parse_study(text, "<fuzz>");
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    if (message.empty() || message.find('\n') != std::string::npos) std::abort();  // one clear line, always
  }
  return 0;
}
