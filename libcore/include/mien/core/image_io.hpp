// Reading images with errors that say what is wrong with the file.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <opencv2/core/mat.hpp>
#include <string>

namespace mien {

// cv::imread flags: cv::IMREAD_GRAYSCALE or cv::IMREAD_COLOR. Throws IoError naming the file
// when it is missing or unreadable, and FormatError when it is not a decodable image or is a
// truncated JPEG (no end-of-image marker).
cv::Mat read_image(const std::string& path, int flags);

}  // namespace mien
