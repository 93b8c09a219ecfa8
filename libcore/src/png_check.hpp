// A PNG checked whole before libpng decodes it: libpng prints "libpng error:" lines on stderr
// for a truncated or corrupt file (OpenCV gives it no handler of its own), beside the tool's own
// message. Walking the chunks and inflating the image data (into a small buffer, only counting)
// finds those files first, so the tool alone says what is wrong.
// Thread-safety: a pure function.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace mien::detail {

// What is wrong with the PNG file `data` (which starts with the PNG signature), or nullopt when
// its chunks are whole with good checksums, its header is valid and its image data inflates to at
// least the bytes its size and pixel format need.
std::optional<std::string> png_problem(const unsigned char* data, std::size_t size);

}  // namespace mien::detail
