// An image's size read from its header, before any pixel is decoded, so that a small file that
// declares a huge picture (a 431 KB PNG of 20000 x 20000) is refused before it takes gigabytes.
// Thread-safety: pure functions; safe from any number of threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

namespace mien {

struct ImageHeaderSize {
  std::int64_t width = 0;
  std::int64_t height = 0;
};

// The width and height a PNG, JPEG, BMP, PNM (P1-P6), TIFF, WebP or Sun raster file declares, read
// from its first bytes; nullopt for other formats and for headers too short or malformed to say.
// Never reads past `size`.
std::optional<ImageHeaderSize> image_size_from_header(const unsigned char* bytes, std::size_t size);

}  // namespace mien
