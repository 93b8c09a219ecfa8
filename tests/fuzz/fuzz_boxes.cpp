// libFuzzer harness: the box file reader (IMAGE X Y W H [ROLL] per line).
#include "fuzz_file.hpp"
#include "mien/shape/box_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return mien::fuzz::read_file(data, size, ".txt",
                               [](const std::string& p) { mien::shape::read_boxes(p); });
}
