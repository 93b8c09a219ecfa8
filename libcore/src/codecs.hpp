// The codecs behind image_codecs.hpp, one per file: libpng (png_codec.cpp), libjpeg
// (jpeg_codec.cpp), EXIF orientation (exif_orientation.cpp) and OpenCV's imgcodecs loaded on
// demand (opencv_codecs.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

namespace mien::detail {

// The result of a decoder: the image, or why there is none. `unsupported` asks the caller to try
// OpenCV instead (a layout this decoder leaves to it, e.g. a CMYK JPEG).
struct Decoded {
  cv::Mat image;
  std::string error;
  bool unsupported = false;
};

// The rows of `image` as the codecs take them: libpng and libjpeg ask for non-const row pointers
// even when they only read (encoding).
inline std::vector<unsigned char*> row_pointers(const cv::Mat& image) {
  std::vector<unsigned char*> rows(std::size_t(image.rows));
  for (int y = 0; y < image.rows; ++y) rows[std::size_t(y)] = const_cast<uchar*>(image.ptr(y));
  return rows;
}

Decoded decode_png(const std::uint8_t* data, std::size_t size, int flags);
std::vector<std::uint8_t> encode_png(const cv::Mat& image, int level);

// `orientation` gets the EXIF orientation (1..8) the file's APP1 segment states, or 1.
Decoded decode_jpeg(const std::uint8_t* data, std::size_t size, int flags, int& orientation);
std::vector<std::uint8_t> encode_jpeg(const cv::Mat& image, int quality);

// The orientation tag (0x0112) of an EXIF block ("Exif\0\0" then a TIFF header), or nullopt.
std::optional<int> exif_orientation(const std::uint8_t* data, std::size_t size);
// Turns `image` upright as EXIF orientation `orientation` (1..8) says (TIFF 6.0 / EXIF 2.3).
void apply_orientation(cv::Mat& image, int orientation);

Decoded decode_with_opencv(const std::uint8_t* data, std::size_t size, int flags);

}  // namespace mien::detail
