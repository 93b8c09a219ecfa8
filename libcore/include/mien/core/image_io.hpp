// Reading images with errors that say what is wrong with the file.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>

namespace mien {

// The largest picture read_image decodes by default: 100 megapixels (a 12000 x 8000 photo; as
// 8-bit colour 300 MB, and the stages' float buffers several times that), or $MIEN_MAX_PIXELS
// when set. Throws InvalidArgument when $MIEN_MAX_PIXELS is not a positive whole number.
constexpr std::int64_t kDefaultMaxImagePixels = 100'000'000;
std::int64_t default_max_image_pixels();
// Replaces the default for this process (the tools' --max-pixels); max_pixels >= 1.
void set_default_max_image_pixels(std::int64_t max_pixels);

// cv::imread flags: cv::IMREAD_GRAYSCALE or cv::IMREAD_COLOR. Throws IoError naming the file
// when it is missing or unreadable, and FormatError when it is not a decodable image, is a
// truncated JPEG (no end-of-image marker), or holds more than `max_pixels`: checked from the
// header before decoding for PNG, JPEG, BMP, PNM, TIFF, WebP and Sun raster files (other formats
// after decoding, which OpenCV bounds at 2^30 pixels), and a file larger than such a picture could
// be (8 bytes a pixel and 16 MiB) is refused before it is read.
cv::Mat read_image(const std::string& path, int flags,
                   std::int64_t max_pixels = default_max_image_pixels());

}  // namespace mien
