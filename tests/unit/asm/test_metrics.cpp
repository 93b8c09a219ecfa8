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
  EXPECT_NEAR(s.at_threshold(0.08).failure_rate, 0.4, 1e-12);
  EXPECT_NEAR(s.at_threshold(0.10).failure_rate, 0.2, 1e-12);
  // AUC@0.08 = mean over faces of max(0, 0.08 - e) / 0.08.
  EXPECT_NEAR(s.at_threshold(0.08).auc, (0.06 + 0.04 + 0.02) / 0.08 / 5, 1e-12);
  EXPECT_NEAR(s.at_threshold(0.10).auc, (0.08 + 0.06 + 0.04 + 0.01) / 0.10 / 5, 1e-12);
  EXPECT_THROW(s.at_threshold(0.05), mien::InvalidArgument);
  const ErrorSummary none = summarise_errors({kMissing, kMissing});
  EXPECT_EQ(none.median, kMissing);
  EXPECT_DOUBLE_EQ(none.at_threshold(0.08).failure_rate, 1.0);
  const auto ced = ced_curve(e, {0.0, 0.05, 0.1});
  EXPECT_DOUBLE_EQ(ced[0], 0.0);
  EXPECT_DOUBLE_EQ(ced[1], 0.4);
  EXPECT_DOUBLE_EQ(ced[2], 0.8);
}

TEST(Metrics, ThresholdsAreTheOnesAskedForInTheirOrder) {
  const std::vector<double> e = {0.01, 0.03, 0.05, kMissing};
  const ErrorSummary s = summarise_errors(e, {0.04, 0.02});
  ASSERT_EQ(s.at.size(), 2u);
  EXPECT_DOUBLE_EQ(s.at[0].threshold, 0.04);
  EXPECT_NEAR(s.at[0].failure_rate, 0.5, 1e-12);  // 0.05 and the missing face
  EXPECT_NEAR(s.at[1].failure_rate, 0.75, 1e-12);
  EXPECT_NEAR(s.at[0].auc, (0.03 + 0.01) / 0.04 / 4, 1e-12);
  EXPECT_NEAR(s.at[1].auc, 0.01 / 0.02 / 4, 1e-12);
  EXPECT_THROW(summarise_errors(e, {0.0}), mien::InvalidArgument);
  EXPECT_THROW(summarise_errors(e, {1.5}), mien::InvalidArgument);
}

TEST(Metrics, ThresholdListsAreParsedOrRefusedByItem) {
  const std::vector<double> t = parse_thresholds("0.08,0.1,0.035");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_DOUBLE_EQ(t[2], 0.035);
  for (const char* bad : {"", "0.08,", "0.08,x", "0.08;0.1", "0", "-0.1", "2", "0.1x", "nan"}) {
    EXPECT_THROW(parse_thresholds(bad), mien::InvalidArgument) << bad;
  }
}

TEST(Metrics, BoxAreaIsTheSquareRootOfTheTruthsBox) {
  const Scheme s = find_scheme("ibug68");
  Shape truth(68);
  for (int i = 0; i < 68; ++i) truth.set(i, 10.0, 20.0);
  truth.set(45, 110.0, 20.0);
  truth.set(8, 60.0, 56.0);  // box 100 x 36: sqrt(area) 60
  EXPECT_NEAR(reference_distance(truth, s, NmeNormalisation::kBoxArea), 60.0, 1e-12);
  Shape pred = truth;
  for (int i = 0; i < 68; ++i) pred.set(i, pred.x(i) + 6.0, pred.y(i));
  EXPECT_NEAR(nme(pred, truth, s, NmeNormalisation::kBoxArea), 0.1, 1e-12);
  EXPECT_EQ(nme_normalisation_from_string("box-area"), NmeNormalisation::kBoxArea);
}

TEST(Metrics, TheIbugSchemeHasThe51And49PointSubsets) {
  const Scheme s = find_scheme("ibug68");
  ASSERT_EQ(s.subsets.count("51"), 1u);
  ASSERT_EQ(s.subsets.count("49"), 1u);
  const auto& p51 = s.subsets.at("51");
  const auto& p49 = s.subsets.at("49");
  EXPECT_EQ(p51.size(), 51u);
  EXPECT_EQ(p49.size(), 49u);
  for (int i : p51) EXPECT_GE(i, 17) << "a jaw point in the 51";
  for (int i : p49) EXPECT_TRUE(i != 60 && i != 64) << "an inner mouth corner in the 49";
  // Only the 51 points count: an error on the jaw alone leaves the 51-point NME at 0.
  Shape truth(68);
  for (int i = 0; i < 68; ++i) truth.set(i, i, 2.0 * i);
  Shape pred = truth;
  for (int i = 0; i < 17; ++i) pred.set(i, pred.x(i) + 5.0, pred.y(i));
  EXPECT_DOUBLE_EQ(nme(pred, truth, s, NmeNormalisation::kOuterCorners, p51), 0.0);
  EXPECT_GT(nme(pred, truth, s, NmeNormalisation::kOuterCorners), 0.0);
}
