// DescriptorKind::kNormal, the paper's descriptor (Cootes et al. 1995, section 5): the derivative
// of the grey levels along the contour normal, normalised by its absolute sum; searched along
// the normal.
#include <algorithm>
#include <cmath>
#include <limits>

#include "mien/shape/descriptor.hpp"

namespace mien::shape {

std::vector<cv::Point2d> contour_normals(const Shape& s, const Scheme& scheme) {
  const int n = s.size();
  std::vector<cv::Point2d> tangent(n, {0.0, 0.0});
  std::vector<bool> on_contour(n, false);
  for (const auto& c : scheme.contours) {
    const int len = static_cast<int>(c.points.size());
    if (len < 2) continue;
    for (int j = 0; j < len; ++j) {
      int prev = j - 1, next = j + 1;
      if (c.closed) {
        prev = (j + len - 1) % len;
        next = (j + 1) % len;
      } else {
        prev = std::max(prev, 0);
        next = std::min(next, len - 1);
      }
      const int i = c.points[j];
      if (i >= n) continue;
      const cv::Point2d t = s.point(c.points[next]) - s.point(c.points[prev]);
      const double norm = std::hypot(t.x, t.y);
      if (norm > 0.0) {
        tangent[i] += t / norm;
        on_contour[i] = true;
      }
    }
  }
  const Eigen::RowVector2d centre = s.centroid();
  std::vector<cv::Point2d> normals(n);
  for (int i = 0; i < n; ++i) {
    cv::Point2d nrm(-tangent[i].y, tangent[i].x);
    double len = std::hypot(nrm.x, nrm.y);
    if (!on_contour[i] || len < 1e-9) {
      nrm = {s.x(i) - centre(0), s.y(i) - centre(1)};
      len = std::hypot(nrm.x, nrm.y);
      if (len < 1e-9) nrm = {1.0, 0.0}, len = 1.0;
    }
    normals[i] = nrm / len;
  }
  return normals;
}

namespace {

inline float bilinear(const cv::Mat& im, double x, double y) {
  const int w = im.cols, h = im.rows;
  x = std::min(std::max(x, 0.0), w - 1.0);
  y = std::min(std::max(y, 0.0), h - 1.0);
  const int x0 = std::min(static_cast<int>(x), w - 2 < 0 ? 0 : w - 2);
  const int y0 = std::min(static_cast<int>(y), h - 2 < 0 ? 0 : h - 2);
  const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float* r0 = im.ptr<float>(y0);
  const float* r1 = im.ptr<float>(y1);
  const float top = r0[x0] + fx * (r0[x1] - r0[x0]);
  const float bot = r1[x0] + fx * (r1[x1] - r1[x0]);
  return top + fy * (bot - top);
}

// ProfileOptions bounds k <= 20 and m <= 30: the strips below fit on the stack.
constexpr int kMaxReach = 20 + 30 + 1;

}  // namespace

void sample_profiles(const cv::Mat& im, cv::Point2d p, cv::Point2d nrm, int k, int m,
                     Eigen::MatrixXd& out) {
  const int reach = k + m + 1;
  const int strip_len = 2 * reach + 1;
  double strip[2 * kMaxReach + 1];
  for (int j = 0; j < strip_len; ++j) {
    const double t = j - reach;
    strip[j] = bilinear(im, p.x + t * nrm.x, p.y + t * nrm.y);
  }
  // Central differences: deriv[j] is the derivative at offset j - (k + m).
  double deriv[2 * (kMaxReach - 1) + 1];
  const int deriv_len = 2 * (k + m) + 1;
  for (int j = 0; j < deriv_len; ++j) deriv[j] = 0.5 * (strip[j + 2] - strip[j]);
  const int len = 2 * k + 1;
  out.resize(2 * m + 1, len);
  for (int c = 0; c <= 2 * m; ++c) {
    double sum = 0.0;
    for (int j = 0; j < len; ++j) sum += std::abs(deriv[c + j]);
    const double inv = 1.0 / std::max(sum, 1e-6);
    for (int j = 0; j < len; ++j) out(c, j) = deriv[c + j] * inv;
  }
}

namespace {

int normal_length(int k) { return 2 * k + 1; }

FeatureImage prepare_normal(const cv::Mat& level_image, int) {
  FeatureImage f;
  f.kind = DescriptorKind::kNormal;
  f.image = level_image;
  return f;
}

void sample_normal(const FeatureImage& f, const Shape& at_level, const Scheme& scheme, int k,
                   Eigen::MatrixXd& rows) {
  rows.resize(at_level.size(), normal_length(k));
  const std::vector<cv::Point2d> normals = contour_normals(at_level, scheme);
  Eigen::MatrixXd one;
  for (int p = 0; p < at_level.size(); ++p) {
    sample_profiles(f.image, at_level.point(p), normals[p], k, 0, one);
    rows.row(p) = one.row(0);
  }
}

Shape search_normal(const FeatureImage& f, const std::vector<PointProfileModel>& models,
                    const Shape& x, const Scheme& scheme, int k, int m) {
  Shape y(x.size());
  const std::vector<cv::Point2d> normals = contour_normals(x, scheme);
  Eigen::MatrixXd profiles;
  Eigen::VectorXd g;
  for (int i = 0; i < x.size(); ++i) {
    sample_profiles(f.image, x.point(i), normals[i], k, m, profiles);
    double best = std::numeric_limits<double>::infinity();
    int best_c = 0;
    for (int c = 0; c < profiles.rows(); ++c) {
      g = profiles.row(c).transpose();
      const double d = models[i].mahalanobis(g);
      if (d < best) {
        best = d;
        best_c = c - m;
      }
    }
    y.set(i, x.x(i) + best_c * normals[i].x, x.y(i) + best_c * normals[i].y);
  }
  return y;
}

}  // namespace

extern const Descriptor kNormalDescriptor;
const Descriptor kNormalDescriptor = {DescriptorKind::kNormal, normal_length, Covariance::kFull,
                                      prepare_normal,          sample_normal, search_normal};

}  // namespace mien::shape
