#include "mien/shape/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "mien/core/error.hpp"
#include "mien/core/statistics.hpp"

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
    case NmeNormalisation::kBoxArea: {
      const cv::Rect2d b = t.bounding_box();
      return std::sqrt(b.width * b.height);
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

const ThresholdSummary& ErrorSummary::at_threshold(double threshold) const {
  for (const auto& t : at)
    if (std::abs(t.threshold - threshold) < 1e-12) return t;
  throw InvalidArgument("error summary: no figures at threshold " + format_number(threshold));
}

void check_thresholds(const std::vector<double>& thresholds) {
  for (double t : thresholds)
    if (!(t > 0.0 && t <= 1.0))
      throw InvalidArgument("threshold " + format_number(t) + " is not in (0, 1]");
}

std::vector<double> parse_thresholds(const std::string& list) {
  std::vector<double> out;
  size_t begin = 0;
  while (true) {  // every item, an empty one (",," or a trailing comma) too
    const size_t end = std::min(list.find(',', begin), list.size());
    const std::string item = list.substr(begin, end - begin);
    size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size())
      throw InvalidArgument("threshold '" + item + "': must be a number in (0, 1]");
    check_thresholds({v});
    out.push_back(v);
    if (end == list.size()) break;
    begin = end + 1;
  }
  return out;
}

ErrorSummary summarise_errors(const std::vector<double>& errors,
                              const std::vector<double>& thresholds) {
  check_thresholds(thresholds);
  ErrorSummary s;
  s.n = static_cast<int>(errors.size());
  for (double t : thresholds) s.at.push_back({t, 0.0, 0.0});
  if (errors.empty()) return s;
  std::vector<double> fitted;
  for (double e : errors) {
    if (std::isfinite(e))
      fitted.push_back(e);
    else
      ++s.missing;
  }
  const size_t n = errors.size();
  if (fitted.empty()) {
    s.mean = s.std = s.median = s.mad = s.max = kMissing;
  } else {
    const double m = fitted.size();
    s.mean = std::accumulate(fitted.begin(), fitted.end(), 0.0) / m;
    s.std = sample_sd(fitted);
    s.median = median(fitted);
    std::vector<double> deviations;
    for (double e : fitted) deviations.push_back(std::abs(e - s.median));
    s.mad = median(deviations);
    s.max = *std::max_element(fitted.begin(), fitted.end());
  }
  auto rate = [&](double t) {
    return double(
               std::count_if(errors.begin(), errors.end(), [&](double e) { return !(e <= t); })) /
           n;
  };
  for (auto& t : s.at) {
    t.failure_rate = rate(t.threshold);
    t.auc = ced_auc(errors, t.threshold);
  }
  return s;
}

}  // namespace mien::shape
