// Sums of doubles that do not depend on the order of their terms. Every term is rounded to a
// multiple of 2^-kFractionBits and added to a 128-bit integer; integer addition is associative,
// so sums made on different threads or machines (the parts of a sharded training run) merge to
// the total of one run, bit for bit. Thread-safety: a value type; share read-only.
#pragma once

#include <array>
#include <cstdint>

namespace mien {

// A GCC and Clang extension (-Wpedantic would warn about the bare keyword).
__extension__ typedef __int128 Int128;
__extension__ typedef unsigned __int128 UInt128;

class ExactSum {
 public:
  // Resolution 2^-48 (3.6e-15); terms up to 2^32 in magnitude; up to 2^46 terms of that size.
  static constexpr int kFractionBits = 48;
  static constexpr double kMaxTerm = 4294967296.0;  // 2^32

  // Throws InvalidArgument for a term that is not finite or not below kMaxTerm in magnitude.
  void add(double term);
  ExactSum& operator+=(const ExactSum& other);
  // The sum, rounded to the nearest double.
  double value() const;
  bool operator==(const ExactSum& other) const { return total_ == other.total_; }

  // The sum as four 32-bit limbs, least significant first, each a whole number that a double
  // holds exactly (the last one signed): how files store it.
  std::array<double, 4> limbs() const;
  // Throws FormatError (with `what` naming the file and key) unless every limb is a whole number
  // in its range.
  static ExactSum from_limbs(const std::array<double, 4>& limbs, const char* what);

 private:
  Int128 total_ = 0;
};

}  // namespace mien
