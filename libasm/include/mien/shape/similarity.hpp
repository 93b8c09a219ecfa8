// 2D similarity transform x' = [a -b; b a] x + t (scale s = |(a,b)|, rotation atan2(b, a)).
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include "mien/shape/shape.hpp"

namespace mien::shape {

struct Similarity {
  double a = 1.0, b = 0.0, tx = 0.0, ty = 0.0;

  static Similarity from_scale_rotation(double scale, double radians, double tx, double ty);
  double scale() const;
  double rotation() const;
  Similarity inverse() const;
  // (this * other)(p) = this(other(p)).
  Similarity operator*(const Similarity& other) const;
  Shape apply(const Shape& s) const;
  Eigen::RowVector2d apply(const Eigen::RowVector2d& p) const;
};

// `s` scaled by k about its centroid (a start box made larger or smaller).
Shape scaled_about_centroid(const Shape& s, double k);

// Least-squares similarity mapping `from` onto `to` (Umeyama / Cootes-Taylor closed form).
// `weights`, when given, weight each point's squared residual.
Similarity align_similarity(const Shape& from, const Shape& to,
                            const Eigen::VectorXd* weights = nullptr);

// As align_similarity, using only the points listed in `indices`.
Similarity align_similarity_on(const Shape& from, const Shape& to, const std::vector<int>& indices);

}  // namespace mien::shape
