#include <gtest/gtest.h>

#include <cmath>

#include "mien/core/error.hpp"
#include "mien/shape/metrics.hpp"
#include "mien/shape/scheme.hpp"

using namespace mien::shape;

TEST(Metrics, NmeByOuterCornersPupilsAndBox) {
  const Scheme s = find_scheme("ibug68");
  Shape truth(68);
  for (int i = 0; i < 68; ++i) truth.set(i, 0.0, 0.0);
  truth.set(36, 0.0, 0.0);
  truth.set(45, 100.0, 0.0);
  truth.set(8, 50.0, 75.0);  // box 100 x 75: diagonal 125
  Shape pred = truth;
  for (int i = 0; i < 68; ++i) pred.set(i, pred.x(i) + 3.0, pred.y(i) + 4.0);  // 5 px each
  EXPECT_NEAR(nme(pred, truth, s, NmeNormalisation::kOuterCorners), 0.05, 1e-12);
  EXPECT_NEAR(nme(pred, truth, s, NmeNormalisation::kBoxDiagonal), 0.04, 1e-12);
  const double pupils = reference_distance(truth, s, NmeNormalisation::kPupils);
  EXPECT_NEAR(pupils, 100.0 / 6.0, 1e-9);  // one point of each eye is set apart
  EXPECT_THROW(nme(Shape(67), truth, s, NmeNormalisation::kOuterCorners), mien::InvalidArgument);
}

TEST(Metrics, CedAucAndFailureRate) {
  const std::vector<double> e = {0.02, 0.04, 0.06, 0.09, kMissing};
  const ErrorSummary s = summarise_errors(e);
  EXPECT_EQ(s.n, 5);
  EXPECT_EQ(s.missing, 1);
  EXPECT_NEAR(s.mean, (0.02 + 0.04 + 0.06 + 0.09) / 4, 1e-12);
  // The spread is over the four predicted faces; the missing one is a failure.
  EXPECT_NEAR(s.median, 0.05, 1e-12);
  EXPECT_NEAR(s.mad, 0.02, 1e-12);  // |0.02 0.04 0.06 0.09 - 0.05| = 0.03 0.01 0.01 0.04
  EXPECT_NEAR(s.max, 0.09, 1e-12);
  const double mean = 0.0525;
  EXPECT_NEAR(s.std,
              std::sqrt((std::pow(0.02 - mean, 2) + std::pow(0.04 - mean, 2) +
                         std::pow(0.06 - mean, 2) + std::pow(0.09 - mean, 2)) /
                        3),
              1e-12);
  EXPECT_NEAR(s.failure_rate_008, 0.4, 1e-12);
  EXPECT_NEAR(s.failure_rate_010, 0.2, 1e-12);
  // AUC@0.08 = mean over faces of max(0, 0.08 - e) / 0.08.
  EXPECT_NEAR(s.auc_008, (0.06 + 0.04 + 0.02) / 0.08 / 5, 1e-12);
  EXPECT_NEAR(s.auc_010, (0.08 + 0.06 + 0.04 + 0.01) / 0.10 / 5, 1e-12);
  const ErrorSummary none = summarise_errors({kMissing, kMissing});
  EXPECT_EQ(none.median, kMissing);
  EXPECT_DOUBLE_EQ(none.failure_rate_008, 1.0);
  const auto ced = ced_curve(e, {0.0, 0.05, 0.1});
  EXPECT_DOUBLE_EQ(ced[0], 0.0);
  EXPECT_DOUBLE_EQ(ced[1], 0.4);
  EXPECT_DOUBLE_EQ(ced[2], 0.8);
}
