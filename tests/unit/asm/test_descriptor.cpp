// The descriptor table: every kind's length, covariance, sampling and search, on images with
// known answers.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "mien/shape/descriptor.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

const DescriptorKind kKinds[] = {DescriptorKind::kNormal, DescriptorKind::kPatch,
                                 DescriptorKind::kHog};

// A smooth, everywhere-textured image: every pixel's neighbourhood is different.
cv::Mat textured(int w = 160, int h = 140) {
  cv::Mat img(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.at<float>(y, x) = float(100 + 40 * std::sin(0.21 * x + 0.05 * y * y / 10) +
                                  30 * std::cos(0.17 * y - 0.02 * x * x / 10));
  return img;
}

TEST(Descriptor, TableRowsHaveTheirKindLengthAndCovariance) {
  EXPECT_EQ(descriptor(DescriptorKind::kNormal).length(4), 9);
  EXPECT_EQ(descriptor(DescriptorKind::kPatch).length(4), 2 * 9 * 9);
  EXPECT_EQ(descriptor(DescriptorKind::kHog).length(16), kHogCells * kHogCells * kHogBins);
  EXPECT_EQ(descriptor(DescriptorKind::kNormal).covariance, Covariance::kFull);
  EXPECT_EQ(descriptor(DescriptorKind::kHog).covariance, Covariance::kDiagonal);
  for (DescriptorKind k : kKinds) {
    EXPECT_EQ(descriptor(k).kind, k);
    EXPECT_EQ(descriptor_kind_from_string(to_string(k)), k);
  }
}

TEST(Descriptor, SamplingGivesOneRowPerPointOfTheKindsLength) {
  const cv::Mat img = textured();
  const Shape ring = mien::test::ellipse(8, 80, 70, 30, 25);
  const Scheme scheme = mien::test::ring_scheme(8);
  for (DescriptorKind k : kKinds) {
    const Descriptor& d = descriptor(k);
    Eigen::MatrixXd rows;
    d.sample(d.prepare(img, 4), ring, scheme, 4, rows);
    EXPECT_EQ(rows.rows(), 8) << to_string(k);
    EXPECT_EQ(rows.cols(), d.length(4)) << to_string(k);
    EXPECT_TRUE(rows.allFinite()) << to_string(k);
  }
}

TEST(Descriptor, TwoDimensionalKindsAreUnitLengthAndZeroOnFlatImages) {
  const cv::Mat img = textured();
  const cv::Mat flat(140, 160, CV_32F, cv::Scalar(90));
  const Shape one(Points(Eigen::RowVector2d(80, 70)));
  const Scheme scheme = mien::test::ring_scheme(1);
  for (DescriptorKind k : {DescriptorKind::kPatch, DescriptorKind::kHog}) {
    const Descriptor& d = descriptor(k);
    Eigen::MatrixXd rows;
    d.sample(d.prepare(img, 8), one, scheme, 8, rows);
    EXPECT_NEAR(rows.row(0).norm(), 1.0, 1e-5) << to_string(k);
    d.sample(d.prepare(flat, 8), one, scheme, 8, rows);
    EXPECT_LT(rows.row(0).norm(), 1e-3) << to_string(k);
  }
}

TEST(Descriptor, HogOfAVerticalEdgeHoldsOnlyHorizontalOrientations) {
  cv::Mat edge(80, 80, CV_32F, cv::Scalar(50));
  edge(cv::Rect(40, 0, 40, 80)).setTo(200);
  const Descriptor& d = descriptor(DescriptorKind::kHog);
  Eigen::MatrixXd rows;
  d.sample(d.prepare(edge, 8), Shape(Points(Eigen::RowVector2d(40, 40))),
           mien::test::ring_scheme(1), 8, rows);
  // The gradient points along +x: bin 0 (angle 0) and its neighbour across 2 pi carry it all.
  double along_x = 0, other = 0;
  for (int c = 0; c < kHogCells * kHogCells; ++c)
    for (int b = 0; b < kHogBins; ++b)
      (b == 0 || b == kHogBins - 1 ? along_x : other) += rows(0, c * kHogBins + b);
  EXPECT_GT(along_x, 0.5);
  EXPECT_LT(other, 1e-3);
}

// The search, given a model whose mean is the descriptor at the true point, comes back to it.
TEST(Descriptor, SearchFindsThePointItsModelWasMadeAt) {
  const cv::Mat img = textured();
  const Scheme scheme = mien::test::ring_scheme(8);
  const Shape truth = mien::test::ellipse(8, 80, 70, 30, 25);
  for (DescriptorKind k : kKinds) {
    const Descriptor& d = descriptor(k);
    const FeatureImage f = d.prepare(img, 4);
    Eigen::MatrixXd rows;
    d.sample(f, truth, scheme, 4, rows);
    std::vector<PointProfileModel> models(8);
    for (int p = 0; p < 8; ++p) {
      models[p].mean = rows.row(p).transpose();
      const int cols = d.covariance == Covariance::kDiagonal ? 1 : int(rows.cols());
      if (d.covariance == Covariance::kDiagonal) {
        models[p].inverse_cov = Eigen::MatrixXd::Ones(rows.cols(), cols);
      } else {
        models[p].inverse_cov = Eigen::MatrixXd::Identity(rows.cols(), cols);
      }
    }
    // Moved 2 px along each point's normal: every kind can reach it.
    const auto normals = contour_normals(truth, scheme);
    Shape start = truth;
    for (int p = 0; p < 8; ++p)
      start.set(p, truth.x(p) + 2 * normals[p].x, truth.y(p) + 2 * normals[p].y);
    const Shape found = d.search(f, models, start, scheme, 4, 3);
    EXPECT_LT(mean_point_distance(found, truth), 0.75) << to_string(k);
  }
}

TEST(Descriptor, NormalsOfACirclePointOutwardOrInward) {
  const Shape ring = mien::test::ellipse(16, 0, 0, 10, 10);
  const auto normals = contour_normals(ring, mien::test::ring_scheme(16));
  for (int i = 0; i < 16; ++i) {
    const double radial = (ring.x(i) * normals[i].x + ring.y(i) * normals[i].y) / 10.0;
    EXPECT_NEAR(std::abs(radial), 1.0, 1e-6) << i;
  }
}

TEST(Descriptor, ProfileOfARampIsFlatAndNormalised) {
  cv::Mat ramp(60, 60, CV_32F);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 60; ++x) ramp.at<float>(y, x) = float(2 * x);
  Eigen::MatrixXd out;
  sample_profiles(ramp, {30, 30}, {1, 0}, 3, 2, out);
  ASSERT_EQ(out.rows(), 5);
  ASSERT_EQ(out.cols(), 7);
  EXPECT_NEAR((out.array() - 1.0 / 7).abs().maxCoeff(), 0.0, 1e-9);
}

TEST(Descriptor, PyramidHalvesEachLevel) {
  const auto pyr = build_pyramid(textured(), 3);
  ASSERT_EQ(pyr.size(), 3u);
  EXPECT_EQ(pyr[1].cols, 80);
  EXPECT_EQ(pyr[2].rows, 35);
  EXPECT_THROW(build_pyramid(cv::Mat(10, 10, CV_8U), 2), mien::InvalidArgument);
}

}  // namespace
