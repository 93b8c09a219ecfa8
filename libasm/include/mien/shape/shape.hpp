// A set of 2D landmarks, 0-based pixel coordinates (the centre of the top-left pixel is (0,0)).
// Thread-safety: a value type; const access from many threads is safe.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/types.hpp>
#include <vector>

namespace mien::shape {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

class Shape {
 public:
  Shape() = default;
  explicit Shape(int n_points) : points_(Points::Zero(n_points, 2)) {}
  explicit Shape(Points points) : points_(std::move(points)) {}

  int size() const { return static_cast<int>(points_.rows()); }
  bool empty() const { return points_.rows() == 0; }
  const Points& points() const { return points_; }
  Points& points() { return points_; }
  double x(int i) const { return points_(i, 0); }
  double y(int i) const { return points_(i, 1); }
  cv::Point2d point(int i) const { return {points_(i, 0), points_(i, 1)}; }
  void set(int i, double x, double y) {
    points_(i, 0) = x;
    points_(i, 1) = y;
  }

  Eigen::RowVector2d centroid() const { return points_.colwise().mean(); }
  // Smallest axis-aligned rectangle holding every point.
  cv::Rect2d bounding_box() const;
  // Root-mean-square distance of the points from their centroid.
  double rms_radius() const;
  bool all_finite() const { return points_.allFinite(); }

  // Stacked (x0, y0, x1, y1, ...) vector, the layout the shape model uses.
  Eigen::VectorXd as_vector() const;
  static Shape from_vector(const Eigen::VectorXd& v);

  std::vector<cv::Point2f> to_cv() const;

 private:
  Points points_;
};

// Mean point-to-point distance between two shapes of the same size.
double mean_point_distance(const Shape& a, const Shape& b);

}  // namespace mien::shape
