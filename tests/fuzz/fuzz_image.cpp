// libFuzzer harness: the image reader (the header's size and the pixel cap, the PNG check, then
// OpenCV's decoders), with a cap of 2^16 pixels so that decoding stays small.
#include <opencv2/imgcodecs.hpp>

#include "fuzz_file.hpp"
#include "mien/core/image_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return mien::fuzz::read_file(data, size, ".img", [](const std::string& p) {
    mien::read_image(p, cv::IMREAD_COLOR, 1 << 16);
  });
}
