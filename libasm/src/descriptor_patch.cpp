// DescriptorKind::kPatch: a (2k+1)^2 patch of image gradients, L2-normalised.
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "descriptor_square.hpp"

namespace mien::shape {
namespace detail {

void gradients(const cv::Mat& level_image, FeatureImage& f) {
  cv::Sobel(level_image, f.gx, CV_32F, 1, 0, 3, 0.125);
  cv::Sobel(level_image, f.gy, CV_32F, 0, 1, 3, 0.125);
}

}  // namespace detail

namespace {

int patch_length(int k) {
  const int side = 2 * k + 1;
  return 2 * side * side;
}

FeatureImage prepare_patch(const cv::Mat& level_image, int) {
  FeatureImage f;
  f.kind = DescriptorKind::kPatch;
  detail::gradients(level_image, f);
  return f;
}

// Pixels outside the image repeat the border.
template <typename T>
void patch_descriptor(const FeatureImage& g, int cx, int cy, int k, T* out) {
  const int w = g.gx.cols, h = g.gx.rows;
  double sq = 0.0;
  int o = 0;
  for (int dy = -k; dy <= k; ++dy) {
    const int y = std::min(std::max(cy + dy, 0), h - 1);
    const float* rx = g.gx.ptr<float>(y);
    const float* ry = g.gy.ptr<float>(y);
    for (int dx = -k; dx <= k; ++dx) {
      const int x = std::min(std::max(cx + dx, 0), w - 1);
      out[o] = rx[x];
      out[o + 1] = ry[x];
      sq += double(rx[x]) * rx[x] + double(ry[x]) * ry[x];
      o += 2;
    }
  }
  const double inv = 1.0 / std::sqrt(sq + 1e-6);
  for (int i = 0; i < o; ++i) out[i] *= inv;
}

void sample_patch(const FeatureImage& f, const Shape& at_level, const Scheme&, int k,
                  Eigen::MatrixXd& rows) {
  detail::sample_square<patch_descriptor<double>>(f, at_level, k, patch_length(k), rows);
}

Shape search_patch(const FeatureImage& f, const std::vector<PointProfileModel>& models,
                   const Shape& x, const Scheme&, int k, int m) {
  return detail::search_square<patch_descriptor<float>>(f, models, x, k, m, patch_length(k));
}

}  // namespace

extern const Descriptor kPatchDescriptor;
const Descriptor kPatchDescriptor = {DescriptorKind::kPatch, patch_length, Covariance::kDiagonal,
                                     prepare_patch,          sample_patch, search_patch};

}  // namespace mien::shape
