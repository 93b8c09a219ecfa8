// libFuzzer harness: the landmark scheme file reader.
#include "fuzz_file.hpp"
#include "mien/shape/scheme.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return mien::fuzz::read_file(data, size, ".yml",
                               [](const std::string& p) { mien::shape::load_scheme(p); });
}
