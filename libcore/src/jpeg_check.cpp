#include "jpeg_check.hpp"

#include <cstdio>

namespace mien::detail {
namespace {

std::string hex(unsigned marker) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%02X", marker & 0xFFu);
  return text;
}

// The position just past a scan's entropy-coded data: the next FF that is not a stuffed zero, a
// fill byte or a restart marker.
std::size_t end_of_scan(const unsigned char* d, std::size_t size, std::size_t pos) {
  while (pos + 1 < size) {
    if (d[pos] != 0xFF) {
      ++pos;
      continue;
    }
    const unsigned next = d[pos + 1];
    if (next == 0x00 || (next >= 0xD0 && next <= 0xD7)) {
      pos += 2;
    } else if (next == 0xFF) {
      ++pos;
    } else {
      return pos;
    }
  }
  return size;
}

}  // namespace

std::optional<std::string> jpeg_problem(const unsigned char* d, std::size_t size) {
  std::size_t pos = 2;
  for (;;) {
    std::size_t stray = 0;
    while (pos < size && d[pos] != 0xFF) ++pos, ++stray;
    while (pos < size && d[pos] == 0xFF) ++pos;  // fill bytes
    if (pos >= size) return std::string("truncated JPEG (no end-of-image marker)");
    const unsigned marker = d[pos++];
    if (stray > 0)
      return "corrupt JPEG: " + std::to_string(stray) + " stray bytes before marker " + hex(marker);
    if (marker == 0xD9) return std::nullopt;                             // end of image
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length
    if (marker == 0xD8 || marker == 0x00)
      return "corrupt JPEG: marker " + hex(marker) + " in place";
    if (size - pos < 2) return std::string("truncated JPEG (no end-of-image marker)");
    const std::size_t length = (std::size_t(d[pos]) << 8) | d[pos + 1];
    if (length < 2)
      return "corrupt JPEG: segment " + hex(marker) + " of length " + std::to_string(length);
    if (size - pos < length) return std::string("truncated JPEG (no end-of-image marker)");
    pos += length;
    if (marker == 0xDA) pos = end_of_scan(d, size, pos);  // start of scan: its coded data follows
  }
}

}  // namespace mien::detail
