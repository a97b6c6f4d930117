// libFuzzer target for the BLM dataset reader (`--dataset FILE`, docs/input-format.md): any bytes
// must give a dataset or std::invalid_argument with one line (tests/fuzz/fuzz_check.hpp).
#include "study/dataset_file.hpp"
#include "tests/fuzz/fuzz_check.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  flexgrip::fuzz::must_parse_or_reject([&] { (void)flexgrip::study::parse_dataset(text, "<fuzz>.json"); });
  return 0;
}
