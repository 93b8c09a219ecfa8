// libFuzzer harness: the image reader (the header's size and the pixel cap, the PNG and JPEG
// checks, then libcore's own PNG and JPEG decoders or OpenCV's for other formats), with a cap of
// 2^16 pixels so that decoding stays small; every input read colour, grey and unchanged (each
// flag takes its own path through libpng's transforms, libjpeg's colour spaces and EXIF).
#include <opencv2/imgcodecs.hpp>

#include "fuzz_file.hpp"
#include "mien/core/image_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return mien::fuzz::read_file(data, size, ".img", [](const std::string& p) {
    for (const int flags : {cv::IMREAD_COLOR, cv::IMREAD_GRAYSCALE, cv::IMREAD_UNCHANGED}) {
      try {
        mien::read_image(p, flags, 1 << 16);
      } catch (const mien::FormatError&) {  // refused: the next flag is read all the same
      } catch (const mien::IoError&) {
      }
    }
  });
}
