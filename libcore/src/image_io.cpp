#include "mien/core/image_io.hpp"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "jpeg_check.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_codecs.hpp"
#include "mien/core/image_header.hpp"
#include "png_check.hpp"

namespace mien {
namespace {

std::atomic<std::int64_t> g_max_pixels{0};  // 0: not set by the program

std::int64_t max_pixels_from_environment() {
  const char* text = std::getenv("MIEN_MAX_PIXELS");
  if (text == nullptr || *text == '\0') return kDefaultMaxImagePixels;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text, &end, 10);
  if (errno != 0 || *end != '\0' || v < 1) {
    throw InvalidArgument(std::string("MIEN_MAX_PIXELS=") + text +
                          ": must be a positive whole number of pixels");
  }
  return v;
}

void check_pixels(const std::string& path, std::int64_t width, std::int64_t height,
                  std::int64_t max_pixels) {
  if (height == 0 || width <= max_pixels / height) return;  // the division cannot overflow
  throw FormatError(path + ": " + std::to_string(width) + "x" + std::to_string(height) +
                    " pixels is more than the cap of " + std::to_string(max_pixels) +
                    " (--max-pixels or MIEN_MAX_PIXELS raise it)");
}

}  // namespace

std::int64_t default_max_image_pixels() {
  const std::int64_t set = g_max_pixels.load();
  return set > 0 ? set : max_pixels_from_environment();
}

void set_default_max_image_pixels(std::int64_t max_pixels) {
  check(max_pixels >= 1, "set_default_max_image_pixels", "max_pixels", max_pixels, ">= 1");
  g_max_pixels.store(max_pixels);
}

cv::Mat read_image(const std::string& path, int flags, std::int64_t max_pixels) {
  check(max_pixels >= 1, "read_image", "max_pixels", max_pixels, ">= 1");
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path + ": cannot read image: no such file");
  if (std::filesystem::is_directory(path, ec))
    throw IoError(path + ": cannot read image: it is a folder");
  const auto file_size = std::filesystem::file_size(path, ec);
  const double largest = 8.0 * double(max_pixels) + 16.0 * 1024 * 1024;
  if (!ec && double(file_size) > largest) {
    throw FormatError(path + ": a file of " + std::to_string(file_size) +
                      " bytes is larger than any image within the cap of " +
                      std::to_string(max_pixels) +
                      " pixels (--max-pixels or MIEN_MAX_PIXELS raise it)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot read image: " + std::strerror(errno));
  std::vector<uchar> bytes;
  if (!ec) {  // one read of the size the file has; a pipe or device is read to its end
    bytes.resize(file_size);
    in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(file_size));
    bytes.resize(std::size_t(in.gcount()));
  } else {
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (bytes.empty()) throw FormatError(path + ": not an image: the file is empty");
  const bool jpeg = bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
  if (jpeg) {
    // libjpeg decodes a cut-off or damaged file with only a warning on stderr.
    if (const auto problem = detail::jpeg_problem(bytes.data(), bytes.size()))
      throw FormatError(path + ": " + *problem);
  }
  const auto declared = image_size_from_header(bytes.data(), bytes.size());
  if (declared) check_pixels(path, declared->width, declared->height, max_pixels);
  const bool png = bytes.size() >= 8 && std::memcmp(bytes.data(), "\x89PNG\r\n\x1a\n", 8) == 0;
  if (png) {
    if (const auto problem = detail::png_problem(bytes.data(), bytes.size()))
      throw FormatError(path + ": corrupt PNG: " + *problem);
  }
  std::string why;
  const cv::Mat img = decode_image(bytes.data(), bytes.size(), flags, &why);
  if (img.empty()) {
    throw FormatError(path + ": not a readable image (" +
                      (why.empty() ? "unknown format or truncated" : why) + ")");
  }
  check_pixels(path, img.cols, img.rows, max_pixels);
  return img;
}

}  // namespace mien
