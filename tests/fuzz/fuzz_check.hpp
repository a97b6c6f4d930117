#pragma once
// What every fuzz target asserts about a parser: the input parses, or it is rejected with
// std::invalid_argument (InputError derives from it) carrying one non-empty line. Any other
// exception escapes to libFuzzer, which reports it; a multi-line message aborts.

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace flexgrip::fuzz {

template <class Parse>
void must_parse_or_reject(Parse&& parse) {
  try {
    parse();
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    if (message.empty() || message.find('\n') != std::string::npos) std::abort();  // one clear line, always
  }
}

}  // namespace flexgrip::fuzz
