// Content digests that name what a model or table was made from. Thread-safety: pure functions.
#pragma once

#include <string>

namespace mien {

// FNV-1a 64-bit digest of `data`, as 16 lower-case hex digits.
std::string fnv1a_hex(const std::string& data);

}  // namespace mien
