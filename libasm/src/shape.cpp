#include "mien/shape/shape.hpp"

#include <string>

#include "mien/core/error.hpp"

namespace mien::shape {

cv::Rect2d Shape::bounding_box() const {
  if (empty()) return {};
  const Eigen::RowVector2d lo = points_.colwise().minCoeff();
  const Eigen::RowVector2d hi = points_.colwise().maxCoeff();
  return {lo(0), lo(1), hi(0) - lo(0), hi(1) - lo(1)};
}

double Shape::rms_radius() const {
  if (empty()) return 0.0;
  const Points centred = points_.rowwise() - centroid();
  return std::sqrt(centred.squaredNorm() / size());
}

Eigen::VectorXd Shape::as_vector() const {
  return Eigen::Map<const Eigen::VectorXd>(points_.data(), points_.size());
}

Shape Shape::from_vector(const Eigen::VectorXd& v) {
  if (v.size() % 2 != 0) {
    throw InvalidArgument("Shape::from_vector: odd vector length " + std::to_string(v.size()));
  }
  Points p = Eigen::Map<const Points>(v.data(), v.size() / 2, 2);
  return Shape(std::move(p));
}

std::vector<cv::Point2f> Shape::to_cv() const {
  std::vector<cv::Point2f> out(size());
  for (int i = 0; i < size(); ++i) out[i] = {float(x(i)), float(y(i))};
  return out;
}

double mean_point_distance(const Shape& a, const Shape& b) {
  if (a.size() != b.size()) {
    throw InvalidArgument("mean_point_distance: shapes of " + std::to_string(a.size()) + " and " +
                          std::to_string(b.size()) + " points");
  }
  if (a.empty()) return 0.0;
  return (a.points() - b.points()).rowwise().norm().mean();
}

}  // namespace mien::shape
