#include "png_check.hpp"

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <vector>

namespace mien::detail {
namespace {

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         std::uint32_t(p[3]);
}

struct Header {
  std::uint64_t width = 0, height = 0;
  int bit_depth = 0, channels = 0, colour_type = 0;
  bool interlaced = false;
};

// IHDR's fields, or the reason they are not a valid PNG header (PNG spec, section 11.2.2).
std::optional<std::string> parse_header(const unsigned char* d, std::uint32_t length, Header& h) {
  if (length != 13) return "IHDR chunk of " + std::to_string(length) + " bytes (13 expected)";
  h.width = be32(d);
  h.height = be32(d + 4);
  h.bit_depth = d[8];
  h.colour_type = d[9];
  h.interlaced = d[12] == 1;
  if (h.width == 0 || h.height == 0) return std::string("zero width or height");
  if (d[10] != 0 || d[11] != 0 || d[12] > 1)
    return std::string("unknown compression, filter or interlace method");
  const int b = h.bit_depth;
  const bool one_to_eight = b == 1 || b == 2 || b == 4 || b == 8;
  switch (h.colour_type) {
    case 0:
      h.channels = 1;
      if (one_to_eight || b == 16) return std::nullopt;
      break;
    case 3:
      h.channels = 1;
      if (one_to_eight) return std::nullopt;
      break;
    case 2:
      h.channels = 3;
      if (b == 8 || b == 16) return std::nullopt;
      break;
    case 4:
      h.channels = 2;
      if (b == 8 || b == 16) return std::nullopt;
      break;
    case 6:
      h.channels = 4;
      if (b == 8 || b == 16) return std::nullopt;
      break;
    default:
      break;
  }
  return "colour type " + std::to_string(h.colour_type) + " with bit depth " + std::to_string(b);
}

// The filtered image data's size: a filter byte and the packed pixels per row, per Adam7 pass
// when interlaced.
std::uint64_t expected_bytes(const Header& h) {
  const auto rows = [&](std::uint64_t w, std::uint64_t n) {
    if (w == 0 || n == 0) return std::uint64_t(0);
    return n * (1 + (w * std::uint64_t(h.bit_depth * h.channels) + 7) / 8);
  };
  if (!h.interlaced) return rows(h.width, h.height);
  static const int pass[7][4] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                                 {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};
  std::uint64_t total = 0;
  for (const auto& p : pass) {
    const auto count = [](std::uint64_t size, int start, int step) {
      return size > std::uint64_t(start) ? (size - start + step - 1) / step : 0;
    };
    total += rows(count(h.width, p[0], p[2]), count(h.height, p[1], p[3]));
  }
  return total;
}

// Inflates the IDAT chunks as they come, keeping only the count of bytes out.
class ImageData {
 public:
  ImageData() { ok_ = inflateInit(&z_) == Z_OK; }
  ~ImageData() { inflateEnd(&z_); }
  // Feeds one chunk's data; the reason if the stream is corrupt.
  std::optional<std::string> feed(const unsigned char* data, std::uint32_t size) {
    if (!ok_) return std::string("cannot inflate (out of memory)");
    z_.next_in = const_cast<unsigned char*>(data);
    z_.avail_in = size;
    while (z_.avail_in > 0 && !ended_) {
      z_.next_out = buffer_.data();
      z_.avail_out = unsigned(buffer_.size());
      const int rc = inflate(&z_, Z_NO_FLUSH);
      produced_ += buffer_.size() - z_.avail_out;
      if (rc == Z_STREAM_END)
        ended_ = true;
      else if (rc == Z_BUF_ERROR && z_.avail_out != 0)
        break;
      else if (rc != Z_OK)
        return std::string("corrupt image data (zlib: ") + (z_.msg ? z_.msg : "error") + ")";
    }
    return std::nullopt;
  }
  std::uint64_t produced() const { return produced_; }

 private:
  z_stream z_{};
  bool ok_ = false, ended_ = false;
  std::uint64_t produced_ = 0;
  std::vector<unsigned char> buffer_ = std::vector<unsigned char>(1 << 16);
};

}  // namespace

std::optional<std::string> png_problem(const unsigned char* data, std::size_t size) {
  std::size_t pos = 8;
  Header header;
  ImageData image;
  bool have_header = false, have_palette = false;
  for (int index = 0;; ++index) {
    if (size - pos < 12) return std::string("truncated (the file ends before its IEND chunk)");
    const std::uint32_t length = be32(data + pos);
    const unsigned char* type = data + pos + 4;
    const std::string name(reinterpret_cast<const char*>(type), 4);
    if (length > 0x7FFFFFFFu || size - pos - 12 < length)
      return "truncated (the " + name + " chunk runs past the end of the file)";
    const unsigned char* body = type + 4;
    const std::uint32_t crc = std::uint32_t(crc32(crc32(0, nullptr, 0), type, 4 + length));
    if (crc != be32(body + length)) return "checksum error in the " + name + " chunk";
    if (index == 0 && name != "IHDR") return std::string("the first chunk is not IHDR");
    if (name == "IHDR") {
      if (index != 0) return std::string("a second IHDR chunk");
      if (auto problem = parse_header(body, length, header)) return problem;
      have_header = true;
    } else if (name == "PLTE") {
      have_palette = true;
    } else if (name == "IDAT") {
      if (header.colour_type == 3 && !have_palette)
        return std::string("a palette image without a PLTE chunk");
      if (auto problem = image.feed(body, length)) return problem;
    } else if (name == "IEND") {
      break;
    }
    pos += 12 + length;
  }
  if (!have_header) return std::string("no IHDR chunk");
  const std::uint64_t needed = expected_bytes(header);
  if (image.produced() < needed) {
    return "truncated image data (" + std::to_string(image.produced()) + " of " +
           std::to_string(needed) + " bytes)";
  }
  return std::nullopt;
}

}  // namespace mien::detail
