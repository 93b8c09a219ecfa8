#include "mien/shape/similarity.hpp"

#include <cmath>
#include <string>

#include "mien/core/error.hpp"

namespace mien::shape {

Similarity Similarity::from_scale_rotation(double scale, double radians, double tx, double ty) {
  return {scale * std::cos(radians), scale * std::sin(radians), tx, ty};
}

double Similarity::scale() const { return std::hypot(a, b); }
double Similarity::rotation() const { return std::atan2(b, a); }

Similarity Similarity::inverse() const {
  const double d = a * a + b * b;
  if (d <= 0.0) throw InvalidArgument("Similarity::inverse: degenerate transform (scale 0)");
  const double ia = a / d, ib = -b / d;
  return {ia, ib, -(ia * tx - ib * ty), -(ib * tx + ia * ty)};
}

Similarity Similarity::operator*(const Similarity& o) const {
  return {a * o.a - b * o.b, a * o.b + b * o.a, a * o.tx - b * o.ty + tx, b * o.tx + a * o.ty + ty};
}

Eigen::RowVector2d Similarity::apply(const Eigen::RowVector2d& p) const {
  return {a * p(0) - b * p(1) + tx, b * p(0) + a * p(1) + ty};
}

Shape Similarity::apply(const Shape& s) const {
  Points out(s.size(), 2);
  for (int i = 0; i < s.size(); ++i) {
    out(i, 0) = a * s.x(i) - b * s.y(i) + tx;
    out(i, 1) = b * s.x(i) + a * s.y(i) + ty;
  }
  return Shape(std::move(out));
}

Similarity align_similarity(const Shape& from, const Shape& to, const Eigen::VectorXd* weights) {
  const int n = from.size();
  if (n != to.size() || n < 2) {
    throw InvalidArgument("align_similarity: needs two shapes of equal size >= 2, got " +
                          std::to_string(from.size()) + " and " + std::to_string(to.size()));
  }
  Eigen::VectorXd w = weights ? *weights : Eigen::VectorXd::Ones(n);
  if (w.size() != n) throw InvalidArgument("align_similarity: weights size mismatch");
  const double wsum = w.sum();
  if (!(wsum > 0.0)) throw InvalidArgument("align_similarity: weights sum to zero");
  const Eigen::RowVector2d cf = (w.transpose() * from.points()) / wsum;
  const Eigen::RowVector2d ct = (w.transpose() * to.points()) / wsum;
  double sxx = 0.0, sxy = 0.0, norm = 0.0;
  for (int i = 0; i < n; ++i) {
    const double fx = from.x(i) - cf(0), fy = from.y(i) - cf(1);
    const double gx = to.x(i) - ct(0), gy = to.y(i) - ct(1);
    sxx += w(i) * (fx * gx + fy * gy);
    sxy += w(i) * (fx * gy - fy * gx);
    norm += w(i) * (fx * fx + fy * fy);
  }
  if (norm <= 0.0) throw InvalidArgument("align_similarity: source shape has all points equal");
  Similarity s{sxx / norm, sxy / norm, 0.0, 0.0};
  const Eigen::RowVector2d moved = s.apply(cf);
  s.tx = ct(0) - moved(0);
  s.ty = ct(1) - moved(1);
  return s;
}

Similarity align_similarity_on(const Shape& from, const Shape& to,
                               const std::vector<int>& indices) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(from.size());
  for (int i : indices) {
    if (i < 0 || i >= from.size()) {
      throw InvalidArgument("align_similarity_on: index " + std::to_string(i) + " out of range");
    }
    w(i) = 1.0;
  }
  return align_similarity(from, to, &w);
}

Shape scaled_about_centroid(const Shape& s, double k) {
  const Eigen::RowVector2d c = s.centroid();
  return Similarity::from_scale_rotation(k, 0.0, c.x() * (1 - k), c.y() * (1 - k)).apply(s);
}

}  // namespace mien::shape
