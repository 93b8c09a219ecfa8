#include "mien/shape/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "mien/core/error.hpp"

namespace mien::shape {

namespace {
Eigen::RowVector2d mean_of(const Shape& s, const std::vector<int>& idx) {
  Eigen::RowVector2d m(0, 0);
  for (int i : idx) m += s.points().row(i);
  return m / double(idx.size());
}
}  // namespace

double reference_distance(const Shape& t, const Scheme& scheme, NmeNormalisation norm) {
  if (t.size() != scheme.n_points)
    throw InvalidArgument("reference_distance: size differs from the scheme");
  switch (norm) {
    case NmeNormalisation::kOuterCorners:
      return (t.points().row(scheme.outer_eye_corners[0]) -
              t.points().row(scheme.outer_eye_corners[1]))
          .norm();
    case NmeNormalisation::kPupils:
      return (mean_of(t, scheme.eyes[0]) - mean_of(t, scheme.eyes[1])).norm();
    case NmeNormalisation::kBoxDiagonal: {
      const cv::Rect2d b = t.bounding_box();
      return std::hypot(b.width, b.height);
    }
  }
  return 0.0;
}

double nme(const Shape& pred, const Shape& truth, const Scheme& scheme, NmeNormalisation norm,
           const std::vector<int>& points) {
  if (pred.size() != truth.size()) {
    throw InvalidArgument("nme: prediction has " + std::to_string(pred.size()) + " points, truth " +
                          std::to_string(truth.size()));
  }
  const double d = reference_distance(truth, scheme, norm);
  if (!(d > 0.0)) throw InvalidArgument("nme: reference distance is zero");
  const auto err = (pred.points() - truth.points()).rowwise().norm();
  if (points.empty()) return err.mean() / d;
  double sum = 0.0;
  for (int i : points) sum += err(i);
  return sum / double(points.size()) / d;
}

std::vector<double> ced_curve(const std::vector<double>& errors,
                              const std::vector<double>& thresholds) {
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> out;
  for (double t : thresholds) {
    const auto n = std::upper_bound(sorted.begin(), sorted.end(), t) - sorted.begin();
    out.push_back(errors.empty() ? 0.0 : double(n) / errors.size());
  }
  return out;
}

double ced_auc(const std::vector<double>& errors, double limit) {
  if (errors.empty() || !(limit > 0.0)) return 0.0;
  // The CED is a step function: its integral up to `limit` is sum over faces of (limit - e)+.
  double area = 0.0;
  for (double e : errors) {
    if (e < limit) area += limit - std::max(e, 0.0);
  }
  return area / (limit * errors.size());
}

ErrorSummary summarise_errors(const std::vector<double>& errors) {
  ErrorSummary s;
  s.n = static_cast<int>(errors.size());
  if (errors.empty()) return s;
  double sum = 0.0;
  int finite = 0;
  for (double e : errors) {
    if (std::isfinite(e)) {
      sum += e;
      ++finite;
    } else {
      ++s.missing;
    }
  }
  s.mean = finite > 0 ? sum / finite : kMissing;
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  s.median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  auto rate = [&](double t) {
    return double(
               std::count_if(errors.begin(), errors.end(), [&](double e) { return !(e <= t); })) /
           n;
  };
  s.failure_rate_008 = rate(0.08);
  s.failure_rate_010 = rate(0.10);
  s.auc_008 = ced_auc(errors, 0.08);
  return s;
}

}  // namespace mien::shape
