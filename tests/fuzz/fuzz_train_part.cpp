// libFuzzer harness: the training part reader (mien-asm-train --merge).
#include "fuzz_file.hpp"
#include "mien/shape/train_part.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return mien::fuzz::read_file(data, size, ".yml",
                               [](const std::string& p) { mien::shape::load_training_part(p); });
}
