// How well a fitted shape agrees with the image: the profile models' cost at its points.
#include <algorithm>
#include <vector>

#include "mien/core/error.hpp"
#include "mien/shape/fit.hpp"
#include "mien/shape/working_frame.hpp"

namespace mien::shape {

double profile_cost(const AsmModel& model, const cv::Mat& gray, const Shape& shape) {
  const ProfileModel& pm = model.profiles;
  if (pm.models.empty() || shape.size() != model.n_points())
    throw InvalidArgument("profile_cost: the shape does not fit the model");
  const double roll = pm.options.upright ? eye_roll(shape, model.scheme) : 0.0;
  const WorkingFrame frame = make_working_frame(gray, shape, pm.options.face_rms_px, roll);
  const Descriptor& kind = descriptor(pm.options.kind);
  const int k = pm.options.half_length;
  const FeatureImage features = kind.prepare(build_pyramid(frame.image, 1)[0], k);
  Eigen::MatrixXd rows;
  kind.sample(features, frame.to_working(shape), model.scheme, k, rows);
  // The median point: a few points on hair or a hand do not decide.
  std::vector<double> costs(rows.rows());
  for (int p = 0; p < rows.rows(); ++p)
    costs[p] = pm.models[0][p].mahalanobis(rows.row(p).transpose()) / double(rows.cols());
  std::nth_element(costs.begin(), costs.begin() + costs.size() / 2, costs.end());
  return costs[costs.size() / 2];
}

}  // namespace mien::shape
