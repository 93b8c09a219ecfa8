// Images decoded from and encoded to memory. PNG and JPEG go through libpng and libjpeg directly;
// every other format through OpenCV's imgcodecs, which is loaded only when such a file is read:
// the 140 libraries it brings take 0.16 s of every process to load, more than a whole portrait
// filter of a megapixel (docs/design-notes.md, "Image codecs").
// The pixels are those cv::imdecode gives for the same bytes and flags (tests/unit/core compares
// them), EXIF orientation of JPEG files included.
// Thread-safety: pure functions; safe from any number of threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace mien {

// Decodes `size` bytes with cv::imread's flags (cv::IMREAD_COLOR, IMREAD_GRAYSCALE,
// IMREAD_UNCHANGED; other flags go to OpenCV). Returns an empty Mat when the bytes are not a
// decodable image, with the reason in `why` when one is known. Does not check a pixel cap:
// read_image does that from the header first.
cv::Mat decode_image(const std::uint8_t* data, std::size_t size, int flags,
                     std::string* why = nullptr);

// A PNG of an 8- or 16-bit image of 1, 3 (BGR) or 4 (BGRA) channels; `level` is zlib's, 0..9
// (1: a third of the default's time for a file about a tenth larger). Throws InvalidArgument for
// another image type or level.
std::vector<std::uint8_t> encode_png(const cv::Mat& image, int level = 1);

// A baseline JPEG of an 8-bit image of 1 or 3 (BGR) channels, or 4 (BGRA, the alpha dropped), at
// `quality` 1..100. Throws InvalidArgument for another image type or quality.
std::vector<std::uint8_t> encode_jpeg(const cv::Mat& image, int quality = 95);

// Where OpenCV's codecs are looked for, for the formats other than PNG and JPEG: the module
// libmien_opencv_codecs beside libmien_core (an installation), else where the build made it.
// Empty when neither exists.
std::string opencv_codecs_module_path();

}  // namespace mien
