#include "mien/core/image_codecs.hpp"

#include <cstring>
#include <opencv2/imgcodecs.hpp>  // the IMREAD_* flags only (an enum: nothing is linked)

#include "codecs.hpp"

namespace mien {

cv::Mat decode_image(const std::uint8_t* data, std::size_t size, int flags, std::string* why) {
  const bool png = size >= 8 && std::memcmp(data, "\x89PNG\r\n\x1a\n", 8) == 0;
  const bool jpeg = size >= 3 && data[0] == 0xFF && data[1] == 0xD8 && data[2] == 0xFF;
  detail::Decoded d;
  int orientation = 1;
  if (png) d = detail::decode_png(data, size, flags);
  if (jpeg) d = detail::decode_jpeg(data, size, flags, orientation);
  if ((!png && !jpeg) || d.unsupported) {
    d = detail::decode_with_opencv(data, size, flags);
    orientation = 1;  // imdecode turned the image upright itself
  }
  if (d.image.empty()) {
    if (why) *why = d.error;
    return {};
  }
  // As cv::imdecode: upright unless the caller asked for the file's pixels unchanged.
  if (flags != cv::IMREAD_UNCHANGED) detail::apply_orientation(d.image, orientation);
  return d.image;
}

std::vector<std::uint8_t> encode_png(const cv::Mat& image, int level) {
  return detail::encode_png(image, level);
}

std::vector<std::uint8_t> encode_jpeg(const cv::Mat& image, int quality) {
  return detail::encode_jpeg(image, quality);
}

}  // namespace mien
