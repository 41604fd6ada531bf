#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return systole::fuzz::run(data, size,
                            [](const std::string& b) { return systole::io::input_from_mesh(systole::io::read_off(b, "fuzz.off")); });
}
