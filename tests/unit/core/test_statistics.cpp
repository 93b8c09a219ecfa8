#include <gtest/gtest.h>

#include <cmath>

#include "mien/core/statistics.hpp"

TEST(Statistics, SampleStandardDeviation) {
  EXPECT_NEAR(mien::sample_sd({1.0, 2.0, 3.0, 4.0}), std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_EQ(mien::sample_sd({7.0}), 0.0);
  EXPECT_EQ(mien::sample_sd({}), 0.0);
}

TEST(Statistics, Median) {
  EXPECT_EQ(mien::median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(mien::median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(mien::median({}), 0.0);
}
