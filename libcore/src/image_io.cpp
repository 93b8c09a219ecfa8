#include "mien/core/image_io.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "mien/core/error.hpp"

namespace mien {

cv::Mat read_image(const std::string& path, int flags) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path + ": cannot read image: no such file");
  if (std::filesystem::is_directory(path, ec))
    throw IoError(path + ": cannot read image: it is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot read image: " + std::strerror(errno));
  const std::vector<uchar> bytes((std::istreambuf_iterator<char>(in)),
                                 std::istreambuf_iterator<char>());
  if (bytes.empty()) throw FormatError(path + ": not an image: the file is empty");
  const bool jpeg = bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
  if (jpeg) {
    // libjpeg decodes a cut-off file into a partly grey picture with only a warning.
    size_t end = bytes.size();
    while (end > 2 && bytes[end - 1] == 0x00) --end;
    if (end < 4 || bytes[end - 2] != 0xFF || bytes[end - 1] != 0xD9) {
      throw FormatError(path + ": truncated JPEG (no end-of-image marker)");
    }
  }
  cv::Mat img;
  try {
    img = cv::imdecode(bytes, flags);
  } catch (const cv::Exception&) {
    img.release();
  }
  if (img.empty()) throw FormatError(path + ": not a readable image (unknown format or truncated)");
  return img;
}

}  // namespace mien
