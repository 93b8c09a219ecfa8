// libFuzzer harness: the image list reader (one image or image,pts per line).
#include "fuzz_file.hpp"
#include "mien/shape/landmark_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return mien::fuzz::read_file(data, size, ".txt",
                               [](const std::string& p) { mien::shape::read_list(p); });
}
