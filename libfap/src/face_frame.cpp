#include "mien/fap/face_frame.hpp"

#include <cmath>

#include "mien/core/error.hpp"

namespace mien::fap {

shape::Shape to_canonical_frame(const shape::Scheme& scheme, const shape::Shape& s) {
  const auto& c = scheme.outer_eye_corners;
  if (c.size() != 2) throw InvalidArgument("scheme " + scheme.name + ": needs 2 outer eye corners");
  // Image x runs from the subject's right eye (36) to the left (45) in ibug68.
  const Eigen::RowVector2d a = s.points().row(c[0]), b = s.points().row(c[1]);
  const Eigen::RowVector2d d = b - a;
  const double len = d.norm();
  if (!(len > 1e-9)) throw InvalidArgument("to_canonical_frame: the eye corners coincide");
  const double angle = std::atan2(d.y(), d.x());
  const Eigen::RowVector2d mid = 0.5 * (a + b);
  const shape::Similarity rot =
      shape::Similarity::from_scale_rotation(kFrameEyeDistance / len, -angle, 0, 0);
  const Eigen::RowVector2d t = -rot.apply(mid);
  shape::Similarity full = rot;
  full.tx = t.x();
  full.ty = t.y();
  return full.apply(s);
}

shape::Similarity rigid_alignment(const shape::Scheme& scheme, const shape::Shape& face,
                                  const shape::Shape& reference) {
  if (scheme.rigid_points.size() < 2)
    throw InvalidArgument("scheme " + scheme.name + ": needs at least 2 rigid points");
  return shape::align_similarity_on(face, reference, scheme.rigid_points);
}

shape::Shape rigid_mean(const shape::Scheme& scheme, const std::vector<shape::Shape>& set) {
  if (set.empty()) throw InvalidArgument("rigid_mean: no shapes");
  shape::Shape mean = to_canonical_frame(scheme, set.front());
  for (int iter = 0; iter < 100; ++iter) {
    shape::Points sum = shape::Points::Zero(mean.size(), 2);
    for (const auto& s : set) sum += rigid_alignment(scheme, s, mean).apply(s).points();
    const shape::Shape next =
        to_canonical_frame(scheme, shape::Shape(shape::Points(sum / double(set.size()))));
    const double move = shape::mean_point_distance(next, mean);
    mean = next;
    if (move < 1e-9 * kFrameEyeDistance) break;
  }
  return mean;
}

}  // namespace mien::fap
