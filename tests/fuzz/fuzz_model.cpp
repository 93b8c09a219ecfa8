// libFuzzer harness: the ASM model file reader.
#include "fuzz_file.hpp"
#include "mien/shape/asm_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return mien::fuzz::read_file(data, size, ".yml",
                               [](const std::string& p) { mien::shape::load_model(p); });
}
