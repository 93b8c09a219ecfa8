// How well a fitted shape agrees with the image: the profile models' cost at its points.
#include <algorithm>
#include <cmath>
#include <vector>

#include "mien/core/error.hpp"
#include "mien/shape/cascade.hpp"
#include "mien/shape/descriptor.hpp"
#include "mien/shape/fit.hpp"
#include "mien/shape/working_frame.hpp"

namespace mien::shape {
namespace {

// The median point's Mahalanobis distance per descriptor value, on the finest level: a few
// points on hair or a hand do not decide.
double median_cost(const ProfileModel& pm, const Eigen::MatrixXd& rows) {
  std::vector<double> costs(rows.rows());
  for (int p = 0; p < rows.rows(); ++p)
    costs[p] = pm.models[0][p].mahalanobis(rows.row(p).transpose()) / double(rows.cols());
  std::nth_element(costs.begin(), costs.begin() + costs.size() / 2, costs.end());
  return costs[costs.size() / 2];
}

// The HOG descriptors of the shape's points in `frame` (placed), sampled from `source` or, where
// it is null, from the frame's own reduction of the photo: the cascade's features with the
// descriptors' grid, summed from the pixels the cells cover alone, and only those pixels sampled.
Eigen::MatrixXd hog_rows(const AsmModel& model, const cv::Mat& gray, const Shape& shape,
                         WorkingFrame& frame, const FrameSource* source) {
  const int cell = hog_cell_size(model.profiles.options.half_length);
  const Shape at = frame.to_working(shape);
  const std::vector<PixelSpan> spans = cascade_cell_spans(at, cell, kHogCells, frame.size);
  if (source != nullptr) {
    render_working_frame(*source, frame, &spans);
  } else {
    render_working_frame(gray, frame, &spans);
  }
  Eigen::VectorXf features;
  frame_cascade_features(frame.image, cell, kHogCells, at, features);
  const int n = cascade_point_features(kHogCells);
  return Eigen::Map<const Eigen::MatrixXf>(features.data(), n, shape.size())
      .transpose()
      .cast<double>();
}

}  // namespace

double profile_cost(const AsmModel& model, const cv::Mat& gray, const Shape& shape) {
  return profile_cost(model, gray, shape, FrameSource{});
}

double profile_cost(const AsmModel& model, const cv::Mat& gray, const FitResult& fit) {
  return profile_cost(model, gray, fit.judged_shape(), fit.source);
}

double profile_cost(const AsmModel& model, const cv::Mat& gray, const Shape& shape,
                    const FrameSource& source) {
  const ProfileModel& pm = model.profiles;
  if (pm.models.empty() || shape.size() != model.n_points())
    throw InvalidArgument("profile_cost: the shape does not fit the model");
  const double roll = pm.options.upright ? eye_roll(shape, model.scheme) : 0.0;
  const Descriptor& kind = descriptor(pm.options.kind);
  const int k = pm.options.half_length;
  if (pm.options.kind == DescriptorKind::kHog) {
    if (!source.region.empty()) {  // no frame to place for an empty source
      // From a fit's reduced photo, only the part of the crop the cells read need be placed
      // (its pixels are the whole crop's), which the source holds more often than the crop.
      const int reach = kHogCells * hog_cell_size(k) / 2 + 2;
      WorkingFrame cut =
          place_working_frame(gray, shape, pm.options.face_rms_px, roll, 0.35, reach);
      if (holds(source, cut)) return median_cost(pm, hog_rows(model, gray, shape, cut, &source));
    }
    // The whole crop, placed as the profile models were trained on it: a crop cut near the
    // points reduces the photo from another origin, which moved the costs by 0.1%.
    WorkingFrame frame = place_working_frame(gray, shape, pm.options.face_rms_px, roll);
    return median_cost(pm, hog_rows(model, gray, shape, frame, nullptr));
  }
  WorkingFrame frame = place_working_frame(gray, shape, pm.options.face_rms_px, roll);
  Eigen::MatrixXd rows;
  // The features are prepared only around the points, as far as a descriptor reads (a HOG one two
  // cells either side of its point, a profile k pixels; Sobel one more): every filter there reads
  // the crop's own pixels around that box (an ROI's filters read its parent's), so the values at
  // the points are the whole crop's, for about half the work.
  render_working_frame(gray, frame);
  const Shape at = frame.to_working(shape);
  const Eigen::Array2d lo = at.points().colwise().minCoeff().transpose().array();
  const Eigen::Array2d hi = at.points().colwise().maxCoeff().transpose().array();
  const int reach = 2 * std::max(k, 2 * hog_cell_size(k)) + 4;
  const int x0 = int(std::floor(lo.x())) - reach, y0 = int(std::floor(lo.y())) - reach;
  const cv::Rect around = cv::Rect(x0, y0, int(std::ceil(hi.x())) + reach + 1 - x0,
                                   int(std::ceil(hi.y())) + reach + 1 - y0) &
                          cv::Rect(0, 0, frame.image.cols, frame.image.rows);
  if (around.area() == 0) throw InvalidArgument("profile_cost: the shape lies outside the image");
  const FeatureImage features = kind.prepare(frame.image(around), k);
  Shape in_box = at;
  for (int p = 0; p < in_box.size(); ++p) in_box.set(p, at.x(p) - around.x, at.y(p) - around.y);
  kind.sample(features, in_box, model.scheme, k, rows);
  return median_cost(pm, rows);
}

}  // namespace mien::shape
