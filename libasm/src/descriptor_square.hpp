// What the 2D descriptor kinds (patch, hog) share: sampling at the rounded points, and the search
// over a square of offsets. Private to libasm.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "mien/shape/descriptor.hpp"

namespace mien::shape::detail {

using DescribeDouble = void (*)(const FeatureImage&, int cx, int cy, int k, double* out);
using DescribeFloat = void (*)(const FeatureImage&, int cx, int cy, int k, float* out);

template <DescribeDouble describe>
void sample_square(const FeatureImage& f, const Shape& at_level, int k, int len,
                   Eigen::MatrixXd& rows) {
  rows.resize(at_level.size(), len);
  Eigen::VectorXd one(len);
  for (int p = 0; p < at_level.size(); ++p) {
    describe(f, int(std::lround(at_level.x(p))), int(std::lround(at_level.y(p))), k, one.data());
    rows.row(p) = one.transpose();
  }
}

// Single precision and a fused diagonal Mahalanobis distance: the search's inner loop.
template <DescribeFloat describe>
Shape search_square(const FeatureImage& f, const std::vector<PointProfileModel>& models,
                    const Shape& x, int k, int m, int len) {
  Shape y(x.size());
  std::vector<float> g(len), mean(len), icov(len);
  for (int i = 0; i < x.size(); ++i) {
    const PointProfileModel& model = models[i];
    for (int j = 0; j < len; ++j)
      mean[j] = float(model.mean[j]), icov[j] = float(model.inverse_cov(j, 0));
    const int cx = int(std::lround(x.x(i))), cy = int(std::lround(x.y(i)));
    float best = std::numeric_limits<float>::infinity();
    int bx = 0, by = 0;
    for (int dy = -m; dy <= m; ++dy) {
      for (int dx = -m; dx <= m; ++dx) {
        describe(f, cx + dx, cy + dy, k, g.data());
        float d = 0.f;
        for (int j = 0; j < len; ++j) {
          const float e = g[j] - mean[j];
          d += e * e * icov[j];
        }
        if (d < best) best = d, bx = dx, by = dy;
      }
    }
    y.set(i, cx + bx, cy + by);
  }
  return y;
}

// Sobel gradients scaled to grey levels per pixel: what both 2D kinds start from.
void gradients(const cv::Mat& level_image, FeatureImage& f);

// Each pixel's gradient magnitude split linearly between the two nearest of kHogBins signed
// orientations, kept sparse: per pixel the lower of its two bins and the magnitude's share in it
// and in the next bin (modulo kHogBins). What the cascade's cells are summed from.
struct SplitBins {
  cv::Mat lower;       // CV_8U, the bin index 0..kHogBins-1
  cv::Mat lower_part;  // CV_32F
  cv::Mat upper_part;  // CV_32F, the share of bin (lower + 1) % kHogBins
};
SplitBins split_bins(const cv::Mat& gx, const cv::Mat& gy);
// The same split as an h x (w * kHogBins) CV_32F image, every bin of every pixel set: what the
// profile search's cells are box-filtered from.
cv::Mat orientation_bins(const cv::Mat& gx, const cv::Mat& gy);

// SIFT's normalisation of `n` histogram values in place (Lowe 2004, section 6.1: unit length,
// clip at 0.2, unit length again): the profile models' HOG and the cascade's features.
void sift_normalise(float* values, int n);

}  // namespace mien::shape::detail
