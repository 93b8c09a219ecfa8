// libFuzzer harness: the 300-W .pts reader.
#include "fuzz_file.hpp"
#include "mien/shape/landmark_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return mien::fuzz::read_file(data, size, ".pts",
                               [](const std::string& p) { mien::shape::read_pts(p); });
}
