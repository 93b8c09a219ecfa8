// A JPEG's marker structure checked before libjpeg decodes it: libjpeg prints "Corrupt JPEG
// data: N extraneous bytes before marker" on stderr (OpenCV gives it no message handler of its
// own) and decodes on. Walking the segments by their lengths, and each scan's entropy-coded data
// to the marker that ends it, finds those bytes first, and a file cut before its end-of-image
// marker too. What lies inside the entropy-coded data is only seen by decoding.
// Thread-safety: a pure function.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace mien::detail {

// What is wrong with the JPEG file `data` (which starts with FF D8 FF), or nullopt.
std::optional<std::string> jpeg_problem(const unsigned char* data, std::size_t size);

}  // namespace mien::detail
