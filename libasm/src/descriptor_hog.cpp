// DescriptorKind::kHog: histograms of signed gradient orientation in a 4x4 grid of cells, SIFT's
// normalisation (Lowe 2004, section 6.1: unit length, clip at 0.2, unit length again).
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "descriptor_square.hpp"

namespace mien::shape {

void detail::sift_normalise(float* values, int n) {
  float sq = 0.f;
  for (int i = 0; i < n; ++i) sq += values[i] * values[i];
  const float inv = 1.f / std::sqrt(sq + 1e-12f);
  float sq2 = 0.f;
  for (int i = 0; i < n; ++i) {
    values[i] = std::min(values[i] * inv, 0.2f);
    sq2 += values[i] * values[i];
  }
  const float inv2 = 1.f / std::sqrt(sq2 + 1e-12f);
  for (int i = 0; i < n; ++i) values[i] *= inv2;
}

detail::SplitBins detail::split_bins(const cv::Mat& gx, const cv::Mat& gy) {
  const int h = gx.rows, w = gx.cols;
  cv::Mat mag, angle;
  cv::cartToPolar(gx, gy, mag, angle);  // angle in [0, 2 pi), vectorised
  SplitBins s{cv::Mat(h, w, CV_8U), cv::Mat(h, w, CV_32F), cv::Mat(h, w, CV_32F)};
  const float per_bin = float(kHogBins / (2 * CV_PI));
  for (int y = 0; y < h; ++y) {
    const float* m = mag.ptr<float>(y);
    const float* a = angle.ptr<float>(y);
    uchar* lower = s.lower.ptr<uchar>(y);
    float* lo = s.lower_part.ptr<float>(y);
    float* up = s.upper_part.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const float pos = a[x] * per_bin;
      const int b0 = int(pos);
      const float t = pos - float(b0);
      lower[x] = uchar(b0 % kHogBins);
      lo[x] = m[x] * (1.f - t);
      up[x] = m[x] * t;
    }
  }
  return s;
}

cv::Mat detail::orientation_bins(const cv::Mat& gx, const cv::Mat& gy) {
  const SplitBins s = split_bins(gx, gy);
  cv::Mat binned(gx.rows, gx.cols * kHogBins, CV_32F, cv::Scalar(0));
  for (int y = 0; y < gx.rows; ++y) {
    const uchar* lower = s.lower.ptr<uchar>(y);
    const float* lo = s.lower_part.ptr<float>(y);
    const float* up = s.upper_part.ptr<float>(y);
    float* out = binned.ptr<float>(y);
    for (int x = 0; x < gx.cols; ++x, out += kHogBins) {
      out[lower[x]] = lo[x];
      out[(lower[x] + 1) % kHogBins] = up[x];
    }
  }
  return binned;
}

namespace {

constexpr int kHogLength = kHogCells * kHogCells * kHogBins;

int hog_length(int) { return kHogLength; }

FeatureImage prepare_hog(const cv::Mat& level_image, int k) {
  FeatureImage f;
  f.kind = DescriptorKind::kHog;
  detail::gradients(level_image, f);
  const cv::Mat binned = detail::orientation_bins(f.gx, f.gy);
  // Sum every cell-sized square (anchor at its top-left; outside the image counts as empty).
  f.cell = hog_cell_size(k);
  cv::Mat cells;
  cv::boxFilter(binned.reshape(kHogBins), cells, -1, cv::Size(f.cell, f.cell), cv::Point(0, 0),
                false, cv::BORDER_CONSTANT);
  f.cells = cells.reshape(1);
  return f;
}

// Single precision throughout: the search calls this for every candidate of every point. Cells
// outside the image count as empty.
void hog_descriptor(const FeatureImage& f, int cx, int cy, int, float* out) {
  const int cell = f.cell;
  const int w = f.gx.cols, h = f.gx.rows;
  const int x0 = cx - 2 * cell, y0 = cy - 2 * cell;
  float* o = out;
  for (int cyi = 0; cyi < kHogCells; ++cyi) {
    const int ya = y0 + cyi * cell;
    const bool row_in = ya >= 0 && ya < h;
    const float* row = row_in ? f.cells.ptr<float>(ya) : nullptr;
    for (int cxi = 0; cxi < kHogCells; ++cxi, o += kHogBins) {
      const int xa = x0 + cxi * cell;
      if (!row_in || xa < 0 || xa >= w) {
        for (int b = 0; b < kHogBins; ++b) o[b] = 0.f;
        continue;
      }
      const float* v = row + xa * kHogBins;
      for (int b = 0; b < kHogBins; ++b) o[b] = v[b];
    }
  }
  detail::sift_normalise(out, kHogLength);
}

// Training reads the same single-precision values, widened.
void hog_descriptor_wide(const FeatureImage& f, int cx, int cy, int k, double* out) {
  float v[kHogLength];
  hog_descriptor(f, cx, cy, k, v);
  for (int i = 0; i < kHogLength; ++i) out[i] = v[i];
}

void sample_hog(const FeatureImage& f, const Shape& at_level, const Scheme&, int k,
                Eigen::MatrixXd& rows) {
  detail::sample_square<hog_descriptor_wide>(f, at_level, k, kHogLength, rows);
}

Shape search_hog(const FeatureImage& f, const std::vector<PointProfileModel>& models,
                 const Shape& x, const Scheme&, int k, int m) {
  return detail::search_square<hog_descriptor>(f, models, x, k, m, kHogLength);
}

}  // namespace

extern const Descriptor kHogDescriptor;
const Descriptor kHogDescriptor = {DescriptorKind::kHog, hog_length, Covariance::kDiagonal,
                                   prepare_hog,          sample_hog, search_hog};

}  // namespace mien::shape
