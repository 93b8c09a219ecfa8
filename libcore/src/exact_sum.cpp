#include "mien/core/exact_sum.hpp"

#include <cmath>
#include <string>

#include "mien/core/error.hpp"

namespace mien {
namespace {

constexpr double kLimb = 4294967296.0;  // 2^32

}  // namespace

void ExactSum::add(double term) {
  if (!std::isfinite(term) || std::fabs(term) >= kMaxTerm) {
    throw InvalidArgument("ExactSum: term " + std::to_string(term) +
                          " is not finite or beyond 2^32 in magnitude");
  }
  // |scaled| < 2^80: a double converts to Int128 exactly once it is a whole number.
  total_ += static_cast<Int128>(std::nearbyint(std::ldexp(term, kFractionBits)));
}

ExactSum& ExactSum::operator+=(const ExactSum& other) {
  total_ += other.total_;
  return *this;
}

double ExactSum::value() const { return std::ldexp(static_cast<double>(total_), -kFractionBits); }

std::array<double, 4> ExactSum::limbs() const {
  std::array<double, 4> out{};
  // Two's complement: the three low limbs are unsigned, the top one carries the sign.
  const UInt128 bits = static_cast<UInt128>(total_);
  for (int i = 0; i < 3; ++i) out[i] = double(static_cast<uint32_t>(bits >> (32 * i)));
  out[3] = double(static_cast<int32_t>(static_cast<uint32_t>(bits >> 96)));
  return out;
}

ExactSum ExactSum::from_limbs(const std::array<double, 4>& limbs, const char* what) {
  for (int i = 0; i < 4; ++i) {
    const double lo = i < 3 ? 0.0 : -kLimb / 2, hi = i < 3 ? kLimb : kLimb / 2;
    if (!(limbs[i] >= lo && limbs[i] < hi) || limbs[i] != std::floor(limbs[i]))
      throw FormatError(std::string(what) + ": not an exact sum (limb " + std::to_string(i) +
                        " out of range)");
  }
  UInt128 bits = static_cast<uint32_t>(static_cast<int64_t>(limbs[3]));
  for (int i = 2; i >= 0; --i) bits = (bits << 32) | static_cast<uint32_t>(limbs[i]);
  ExactSum s;
  s.total_ = static_cast<Int128>(bits);
  return s;
}

}  // namespace mien
