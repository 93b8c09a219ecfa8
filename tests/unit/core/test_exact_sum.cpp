// ExactSum: sums that do not depend on the order of their terms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "mien/core/error.hpp"
#include "mien/core/exact_sum.hpp"

namespace {

using mien::ExactSum;

std::vector<double> random_terms(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> big(0.0, 1e4), small(0.0, 1e-6);
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = i % 2 ? big(rng) : small(rng);
  return t;
}

TEST(ExactSum, AnyOrderAndAnySplitGiveTheSameBits) {
  std::vector<double> t = random_terms(20000, 3);
  ExactSum forward;
  for (double x : t) forward.add(x);
  std::shuffle(t.begin(), t.end(), std::mt19937(9));
  ExactSum first, second;
  for (size_t i = 0; i < t.size(); ++i) (i < 7001 ? first : second).add(t[i]);
  second += first;
  EXPECT_TRUE(second == forward);
  EXPECT_EQ(second.value(), forward.value());
  // The plain double sums of the two orders differ; the exact one is the long double sum
  // within the rounding of each term to 2^-48.
  long double reference = 0;
  for (double x : t) reference += x;
  EXPECT_NEAR(forward.value(), double(reference), 20000 * std::ldexp(1.0, -48) + 1e-9);
}

TEST(ExactSum, KnownValuesNegativesAndLimbs) {
  ExactSum s;
  s.add(0.5);
  s.add(-2.25);
  s.add(1e9);
  EXPECT_EQ(s.value(), 1e9 - 1.75);
  const ExactSum back = ExactSum::from_limbs(s.limbs(), "test");
  EXPECT_TRUE(back == s);
  ExactSum negative;
  negative.add(-3.0);
  EXPECT_EQ(ExactSum::from_limbs(negative.limbs(), "test").value(), -3.0);
  EXPECT_EQ(negative.limbs()[3], -1.0);  // the sign lives in the top limb
}

TEST(ExactSum, RefusesWhatItCannotHoldExactly) {
  ExactSum s;
  EXPECT_THROW(s.add(std::numeric_limits<double>::infinity()), mien::InvalidArgument);
  EXPECT_THROW(s.add(std::nan("")), mien::InvalidArgument);
  EXPECT_THROW(s.add(-ExactSum::kMaxTerm), mien::InvalidArgument);
  EXPECT_NO_THROW(s.add(ExactSum::kMaxTerm / 2));
  EXPECT_THROW(ExactSum::from_limbs({0.5, 0, 0, 0}, "f.yml"), mien::FormatError);
  EXPECT_THROW(ExactSum::from_limbs({4294967296.0, 0, 0, 0}, "f.yml"), mien::FormatError);
  EXPECT_THROW(ExactSum::from_limbs({0, 0, 0, 2147483648.0}, "f.yml"), mien::FormatError);
  EXPECT_THROW(ExactSum::from_limbs({0, -1, 0, 0}, "f.yml"), mien::FormatError);
}

}  // namespace
