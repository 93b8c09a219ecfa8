// Content digests that name what a model or table was made from. Thread-safety: pure functions.
#pragma once

#include <string>

namespace mien {

// An FNV-1a style 64-bit digest of `data`, as 16 lower-case hex digits. Note: its offset basis,
// 1469598103934665603, is the published FNV-1a basis (14695981039346656037) without its last
// digit, as the first models were made; it is kept so that the digests recorded in shipped
// models and tables stay valid. It names inputs; it is no cryptographic hash.
std::string fnv1a_hex(const std::string& data);

}  // namespace mien
