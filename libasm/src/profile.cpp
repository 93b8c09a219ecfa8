#include "mien/shape/profile.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "mien/core/error.hpp"

namespace mien::shape {

const char* to_string(ProfileKind k) {
  switch (k) {
    case ProfileKind::kNormal:
      return "normal";
    case ProfileKind::kPatch:
      return "patch";
    case ProfileKind::kHog:
      return "hog";
  }
  return "?";
}

ProfileKind profile_kind_from_string(const std::string& s) {
  if (s == "normal") return ProfileKind::kNormal;
  if (s == "patch") return ProfileKind::kPatch;
  if (s == "hog") return ProfileKind::kHog;
  throw InvalidArgument("profile kind: unknown value '" + s + "' (normal, patch, hog)");
}

int ProfileOptions::descriptor_length() const {
  const int side = 2 * half_length + 1;
  switch (kind) {
    case ProfileKind::kNormal:
      return side;
    case ProfileKind::kPatch:
      return 2 * side * side;
    case ProfileKind::kHog:
      return kHogCells * kHogCells * kHogBins;
  }
  return 0;
}

void ProfileOptions::validate() const {
  auto bad = [](const std::string& what, double v) {
    throw InvalidArgument("ProfileOptions: " + what + " out of range: " + std::to_string(v));
  };
  if (levels < 1 || levels > 6) bad("levels (1..6)", levels);
  if (half_length < 1 || half_length > 20) bad("half_length (1..20)", half_length);
  if (search_half_length < 1 || search_half_length > 30)
    bad("search_half_length (1..30)", search_half_length);
  if (!(face_rms_px >= 10.0 && face_rms_px <= 500.0)) bad("face_rms_px (10..500)", face_rms_px);
  if (!(regularisation >= 0.0)) bad("regularisation (>= 0)", regularisation);
}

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

std::vector<cv::Mat> build_pyramid(const cv::Mat& gray_float, int levels) {
  if (gray_float.type() != CV_32F) throw InvalidArgument("build_pyramid: image must be CV_32F");
  std::vector<cv::Mat> pyr{gray_float};
  for (int l = 1; l < levels; ++l) {
    cv::Mat down;
    if (pyr.back().cols < 8 || pyr.back().rows < 8) {
      down = pyr.back().clone();
    } else {
      cv::pyrDown(pyr.back(), down);
    }
    pyr.push_back(down);
  }
  return pyr;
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

}  // namespace

void sample_profiles(const cv::Mat& im, cv::Point2d p, cv::Point2d nrm, int k, int m,
                     Eigen::MatrixXd& out) {
  const int reach = k + m + 1;
  const int strip_len = 2 * reach + 1;
  double strip[2 * (20 + 30 + 1) + 1];
  for (int j = 0; j < strip_len; ++j) {
    const double t = j - reach;
    strip[j] = bilinear(im, p.x + t * nrm.x, p.y + t * nrm.y);
  }
  // Central differences: deriv[j] is the derivative at offset j - (k + m).
  double deriv[2 * (20 + 30) + 1];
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

double PointProfileModel::mahalanobis(const Eigen::VectorXd& g) const {
  const Eigen::VectorXd d = g - mean;
  if (inverse_cov.cols() == 1) return d.dot(inverse_cov.col(0).cwiseProduct(d));
  return d.dot(inverse_cov * d);
}

FeatureImage feature_image(ProfileKind kind, const cv::Mat& level_image, int k) {
  if (kind == ProfileKind::kNormal)
    throw InvalidArgument("feature_image: 1D profiles read the image itself");
  FeatureImage f;
  f.kind = kind;
  cv::Sobel(level_image, f.gx, CV_32F, 1, 0, 3, 0.125);
  cv::Sobel(level_image, f.gy, CV_32F, 0, 1, 3, 0.125);
  if (kind == ProfileKind::kPatch) return f;
  // Magnitude split linearly between the two nearest of kHogBins signed orientations, written
  // straight into an interleaved kHogBins-channel image (every bin of every pixel is set).
  const int h = level_image.rows, w = level_image.cols;
  cv::Mat mag, angle;
  cv::cartToPolar(f.gx, f.gy, mag, angle);  // angle in [0, 2 pi), vectorised
  cv::Mat binned(h, w * kHogBins, CV_32F);
  const float per_bin = float(kHogBins / (2 * CV_PI));
  for (int y = 0; y < h; ++y) {
    const float* m = mag.ptr<float>(y);
    const float* a = angle.ptr<float>(y);
    float* out = binned.ptr<float>(y);
    for (int x = 0; x < w; ++x, out += kHogBins) {
      for (int b = 0; b < kHogBins; ++b) out[b] = 0.f;
      const float pos = a[x] * per_bin;
      const int b0 = int(pos);
      const float t = pos - float(b0);
      out[b0 % kHogBins] += m[x] * (1.f - t);
      out[(b0 + 1) % kHogBins] += m[x] * t;
    }
  }
  // Sum every cell-sized square (anchor at its top-left; outside the image counts as empty).
  f.cell = hog_cell_size(k);
  cv::Mat cells;
  cv::boxFilter(binned.reshape(kHogBins), cells, -1, cv::Size(f.cell, f.cell), cv::Point(0, 0),
                false, cv::BORDER_CONSTANT);
  f.cells = cells.reshape(1);
  return f;
}

namespace {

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

// Single precision throughout: the search calls this for every candidate of every point.
void hog_descriptor(const FeatureImage& f, int cx, int cy, float* out) {
  const int cell = f.cell;
  const int w = f.gx.cols, h = f.gx.rows;
  const int x0 = cx - 2 * cell, y0 = cy - 2 * cell;
  float* o = out;
  float sq = 0.f;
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
      for (int b = 0; b < kHogBins; ++b) {
        o[b] = v[b];
        sq += v[b] * v[b];
      }
    }
  }
  // SIFT's normalisation: unit length, clip at 0.2, unit length again.
  constexpr int n = kHogCells * kHogCells * kHogBins;
  const float inv = 1.f / std::sqrt(sq + 1e-12f);
  float sq2 = 0.f;
  for (int i = 0; i < n; ++i) {
    const float v = std::min(out[i] * inv, 0.2f);
    out[i] = v;
    sq2 += v * v;
  }
  const float inv2 = 1.f / std::sqrt(sq2 + 1e-12f);
  for (int i = 0; i < n; ++i) out[i] *= inv2;
}

}  // namespace

void describe(const FeatureImage& f, int cx, int cy, int k, double* out) {
  if (f.kind == ProfileKind::kHog) {
    float v[kHogCells * kHogCells * kHogBins];
    hog_descriptor(f, cx, cy, v);
    for (int i = 0; i < kHogCells * kHogCells * kHogBins; ++i) out[i] = v[i];
  } else {
    patch_descriptor(f, cx, cy, k, out);
  }
}

void describe(const FeatureImage& f, int cx, int cy, int k, float* out) {
  if (f.kind == ProfileKind::kHog) {
    hog_descriptor(f, cx, cy, out);
  } else {
    patch_descriptor(f, cx, cy, k, out);
  }
}

ProfileModel build_profile_model(const std::vector<std::vector<Eigen::MatrixXd>>& samples,
                                 const ProfileOptions& options) {
  options.validate();
  const int len = options.descriptor_length();
  const bool diagonal = options.kind != ProfileKind::kNormal;
  ProfileModel pm;
  pm.options = options;
  for (const auto& level : samples) {
    std::vector<PointProfileModel> models;
    for (const Eigen::MatrixXd& rows : level) {
      if (rows.rows() < 2 || rows.cols() != len) {
        throw InvalidArgument("build_profile_model: needs >= 2 descriptors of length " +
                              std::to_string(len) + " per point");
      }
      PointProfileModel m;
      m.mean = rows.colwise().mean().transpose();
      const Eigen::MatrixXd centred = rows.rowwise() - m.mean.transpose();
      if (diagonal) {
        Eigen::VectorXd var = centred.colwise().squaredNorm().transpose() / double(rows.rows() - 1);
        var.array() += options.regularisation * var.mean() + 1e-12;
        m.inverse_cov = var.cwiseInverse();
      } else {
        Eigen::MatrixXd cov = centred.transpose() * centred / double(rows.rows() - 1);
        const double mean_var = cov.trace() / len;
        cov.diagonal().array() += options.regularisation * mean_var + 1e-12;
        m.inverse_cov = cov.ldlt().solve(Eigen::MatrixXd::Identity(len, len));
      }
      models.push_back(std::move(m));
    }
    pm.models.push_back(std::move(models));
  }
  return pm;
}

}  // namespace mien::shape
