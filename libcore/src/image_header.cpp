#include "mien/core/image_header.hpp"

#include <cstring>

namespace mien {
namespace {

// A bounds-checked view of the file's first bytes; every read past the end answers "unknown".
class Bytes {
 public:
  Bytes(const unsigned char* data, std::size_t size) : data_(data), size_(size) {}
  bool has(std::size_t pos, std::size_t n) const { return pos <= size_ && n <= size_ - pos; }
  bool starts_with(std::size_t pos, const char* text) const {
    const std::size_t n = std::strlen(text);
    return has(pos, n) && std::memcmp(data_ + pos, text, n) == 0;
  }
  unsigned at(std::size_t pos) const { return data_[pos]; }
  std::uint32_t be(std::size_t pos, int n) const {
    std::uint32_t v = 0;
    for (int i = 0; i < n; ++i) v = (v << 8) | data_[pos + i];
    return v;
  }
  std::uint32_t le(std::size_t pos, int n) const {
    std::uint32_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | data_[pos + i];
    return v;
  }

 private:
  const unsigned char* data_;
  std::size_t size_;
};

using Size = std::optional<ImageHeaderSize>;

Size png(const Bytes& b) {  // the IHDR chunk comes first: width and height big-endian
  if (!b.starts_with(12, "IHDR") || !b.has(16, 8)) return std::nullopt;
  return ImageHeaderSize{b.be(16, 4), b.be(20, 4)};
}

// The first start-of-frame marker's size; markers before it are skipped by their lengths.
Size jpeg(const Bytes& b) {
  std::size_t pos = 2;
  while (b.has(pos, 1)) {
    if (b.at(pos) != 0xFF) {  // stray bytes between segments: libjpeg skips them too
      ++pos;
      continue;
    }
    while (b.has(pos, 1) && b.at(pos) == 0xFF) ++pos;  // fill bytes
    if (!b.has(pos, 1)) return std::nullopt;
    const unsigned marker = b.at(pos);
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      ++pos;
      continue;
    }
    if (marker == 0xD9 || marker == 0xDA || !b.has(pos + 1, 2)) return std::nullopt;
    const std::uint32_t length = b.be(pos + 1, 2);
    if (length < 2) return std::nullopt;
    const bool sof =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (!b.has(pos + 4, 4)) return std::nullopt;
      return ImageHeaderSize{b.be(pos + 6, 2), b.be(pos + 4, 2)};
    }
    pos += 1 + length;
  }
  return std::nullopt;
}

Size bmp(const Bytes& b) {
  if (!b.has(14, 4)) return std::nullopt;
  const std::uint32_t dib = b.le(14, 4);
  if (dib == 12) {  // OS/2 core header: 16-bit sizes
    if (!b.has(18, 4)) return std::nullopt;
    return ImageHeaderSize{b.le(18, 2), b.le(20, 2)};
  }
  if (!b.has(18, 8)) return std::nullopt;
  const auto width = std::int32_t(b.le(18, 4));
  const auto height = std::int32_t(b.le(22, 4));  // negative: stored top-down
  return ImageHeaderSize{width < 0 ? -std::int64_t(width) : width,
                         height < 0 ? -std::int64_t(height) : height};
}

// P1-P6: "P6", then width and height as decimal tokens between whitespace and # comments. A
// number too long to be a size reads as one beyond any cap. Any other byte between the numbers is
// skipped as OpenCV 4.6's reader skips it: "P6 1000132r860" is 1000132 x 860 to it (found by
// fuzz_image: a 25-byte file that had it allocate 2.6 GB), so it must be that here too.
Size pnm(const Bytes& b) {
  std::size_t pos = 2;
  std::int64_t values[2] = {0, 0};
  for (std::int64_t& value : values) {
    while (b.has(pos, 1)) {
      const unsigned c = b.at(pos);
      if (c == '#') {
        while (b.has(pos, 1) && b.at(pos) != '\n') ++pos;
      } else if (c < '0' || c > '9') {
        ++pos;
      } else {
        break;
      }
    }
    int digits = 0;
    while (b.has(pos, 1) && b.at(pos) >= '0' && b.at(pos) <= '9') {
      if (digits++ < 13) value = value * 10 + (b.at(pos) - '0');
      ++pos;
    }
    if (digits == 0 || !b.has(pos, 1)) return std::nullopt;  // a number the file cuts may go on
  }
  return ImageHeaderSize{values[0], values[1]};
}

// The first image file directory's ImageWidth (256) and ImageLength (257) tags.
Size tiff(const Bytes& b, bool little) {
  auto read = [&](std::size_t pos, int n) { return little ? b.le(pos, n) : b.be(pos, n); };
  if (!b.has(4, 4)) return std::nullopt;
  const std::size_t ifd = read(4, 4);
  if (!b.has(ifd, 2)) return std::nullopt;
  const std::uint32_t entries = read(ifd, 2);
  std::int64_t width = -1, height = -1;
  for (std::uint32_t i = 0; i < entries; ++i) {
    const std::size_t e = ifd + 2 + 12 * std::size_t(i);
    if (!b.has(e, 12)) return std::nullopt;
    const std::uint32_t tag = read(e, 2), type = read(e + 2, 2);
    if (tag != 256 && tag != 257) continue;
    std::int64_t value;
    if (type == 3) {
      value = read(e + 8, 2);
    } else if (type == 4) {
      value = read(e + 8, 4);
    } else {
      return std::nullopt;
    }
    (tag == 256 ? width : height) = value;
    if (width >= 0 && height >= 0) return ImageHeaderSize{width, height};
  }
  return std::nullopt;
}

Size webp(const Bytes& b) {  // RIFF....WEBP, then the first chunk: lossy, lossless or extended
  if (b.starts_with(12, "VP8 ") && b.has(23, 7) && b.at(23) == 0x9D && b.at(24) == 0x01 &&
      b.at(25) == 0x2A) {
    return ImageHeaderSize{b.le(26, 2) & 0x3FFF, b.le(28, 2) & 0x3FFF};
  }
  if (b.starts_with(12, "VP8L") && b.has(20, 5) && b.at(20) == 0x2F) {
    const std::uint32_t bits = b.le(21, 4);
    return ImageHeaderSize{(bits & 0x3FFF) + 1, ((bits >> 14) & 0x3FFF) + 1};
  }
  if (b.starts_with(12, "VP8X") && b.has(24, 6)) {
    return ImageHeaderSize{std::int64_t(b.le(24, 3)) + 1, std::int64_t(b.le(27, 3)) + 1};
  }
  return std::nullopt;
}

}  // namespace

std::optional<ImageHeaderSize> image_size_from_header(const unsigned char* data, std::size_t size) {
  const Bytes b(data, size);
  if (b.starts_with(0, "\x89PNG\r\n\x1a\n")) return png(b);
  if (b.has(0, 3) && b.at(0) == 0xFF && b.at(1) == 0xD8 && b.at(2) == 0xFF) return jpeg(b);
  if (b.starts_with(0, "BM")) return bmp(b);
  if (b.has(0, 2) && b.at(0) == 'P' && b.at(1) >= '1' && b.at(1) <= '6') return pnm(b);
  if (b.starts_with(0, "II*") && b.has(3, 1) && b.at(3) == 0) return tiff(b, true);
  if (b.starts_with(0, "MM") && b.has(2, 2) && b.at(2) == 0 && b.at(3) == 42) return tiff(b, false);
  if (b.starts_with(0, "RIFF") && b.starts_with(8, "WEBP")) return webp(b);
  if (b.has(0, 12) && b.be(0, 4) == 0x59A66A95u) return ImageHeaderSize{b.be(4, 4), b.be(8, 4)};
  return std::nullopt;
}

}  // namespace mien
