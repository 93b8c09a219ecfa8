#include "mien/core/digest.hpp"

#include <cstdint>
#include <iomanip>
#include <sstream>

namespace mien {

std::string fnv1a_hex(const std::string& data) {
  // FNV-1a's 64-bit prime (Fowler, Noll, Vo); the basis is explained in digest.hpp.
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : data) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  std::ostringstream o;
  o << std::hex << std::setw(16) << std::setfill('0') << h;
  return o.str();
}

}  // namespace mien
