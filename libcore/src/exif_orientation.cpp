// EXIF orientation: the APP1 block "Exif\0\0" holds a TIFF structure whose first image file
// directory (IFD0) may carry tag 0x0112, a SHORT from 1 (upright) to 8 (EXIF 2.3, section 4.6.4;
// TIFF 6.0, section 2). Every offset is checked against the block: the bytes are the file's.
#include <algorithm>
#include <opencv2/core.hpp>

#include "codecs.hpp"

namespace mien::detail {
namespace {

struct Reader {
  const std::uint8_t* data;
  std::size_t size;
  bool little;
  std::uint32_t u16(std::size_t at) const {
    return little ? data[at] | (data[at + 1] << 8) : (data[at] << 8) | data[at + 1];
  }
  std::uint32_t u32(std::size_t at) const {
    return little ? u16(at) | (u16(at + 2) << 16) : (u16(at) << 16) | u16(at + 2);
  }
};

}  // namespace

std::optional<int> exif_orientation(const std::uint8_t* data, std::size_t size) {
  constexpr std::uint8_t kExif[] = {'E', 'x', 'i', 'f', 0, 0};
  if (size < sizeof kExif + 8 || !std::equal(kExif, kExif + sizeof kExif, data))
    return std::nullopt;
  const Reader tiff{data + sizeof kExif, size - sizeof kExif, data[sizeof kExif] == 'I'};
  const bool byte_order_known =
      (tiff.data[0] == 'I' && tiff.data[1] == 'I') || (tiff.data[0] == 'M' && tiff.data[1] == 'M');
  if (!byte_order_known || tiff.u16(2) != 42) return std::nullopt;
  const std::size_t ifd = tiff.u32(4);
  if (ifd > tiff.size || tiff.size - ifd < 2) return std::nullopt;
  const std::size_t entries = tiff.u16(ifd);
  for (std::size_t k = 0; k < entries; ++k) {
    const std::size_t at = ifd + 2 + 12 * k;
    if (at > tiff.size || tiff.size - at < 12) return std::nullopt;
    if (tiff.u16(at) != 0x0112) continue;
    if (tiff.u16(at + 2) != 3 || tiff.u32(at + 4) != 1) return std::nullopt;  // one SHORT
    const int value = int(tiff.u16(at + 8));
    if (value < 1 || value > 8) return std::nullopt;
    return value;
  }
  return std::nullopt;
}

void apply_orientation(cv::Mat& image, int orientation) {
  // 2-4 mirror or turn by 180 degrees; 5-8 also swap the axes (the stored rows are columns).
  switch (orientation) {
    case 2:
      cv::flip(image, image, 1);
      break;
    case 3:
      cv::flip(image, image, -1);
      break;
    case 4:
      cv::flip(image, image, 0);
      break;
    case 5:
      cv::transpose(image, image);
      break;
    case 6:  // the camera turned clockwise: turn back by 90 degrees clockwise
      cv::transpose(image, image);
      cv::flip(image, image, 1);
      break;
    case 7:
      cv::transpose(image, image);
      cv::flip(image, image, -1);
      break;
    case 8:
      cv::transpose(image, image);
      cv::flip(image, image, 0);
      break;
    default:
      break;
  }
}

}  // namespace mien::detail
