#include "mien/fap/synthesis.hpp"

#include "mien/core/error.hpp"
#include "mien/fap/warp.hpp"

namespace mien::fap {

Synthesis synthesise_expression(const cv::Mat& photo, const shape::Scheme& scheme,
                                const shape::Shape& neutral, const shape::Shape& target,
                                const SynthesisOptions& options) {
  if (neutral.size() != scheme.n_points || target.size() != scheme.n_points)
    throw InvalidArgument("synthesise_expression: the shapes do not have the scheme's points");
  Synthesis s;
  // Crossed inner lips would fold the lip triangles of any opening move: let them meet instead,
  // and carry the same correction to the target.
  const shape::Shape neutral_fixed = uncross_inner_lips(scheme, neutral);
  const shape::Shape target_fixed(
      shape::Points(target.points() + (neutral_fixed.points() - neutral.points())));
  s.mesh = build_mesh(neutral_fixed, photo.size(), options.mesh, &target_fixed);
  const Mesh& mesh = s.mesh;
  std::vector<char> ignore;
  if (options.fill_mouth) {
    for (const auto& c : scheme.contours)
      if (c.name == "inner_lips") ignore = triangles_within(mesh, c.points);
  }
  const std::vector<char>* skip = ignore.empty() ? nullptr : &ignore;
  const auto requested = moved_vertices(mesh, target_fixed);
  s.folded = int(folded_triangles(mesh, requested, skip).size());
  s.step =
      options.limit_foldover && s.folded > 0 ? largest_unfolded_step(mesh, requested, skip) : 1.0;
  s.shape = target_fixed;
  if (s.step < 1.0) {
    shape::Points p =
        neutral_fixed.points() + s.step * (target_fixed.points() - neutral_fixed.points());
    s.shape = shape::Shape(p);
  }
  WarpResult w = warp_piecewise_affine(photo, mesh, moved_vertices(mesh, s.shape));
  s.moved_triangles = w.moved_triangles;
  s.image = std::move(w.image);
  if (options.fill_mouth)
    s.mouth = fill_open_mouth(s.image, photo, mesh, scheme, neutral_fixed, s.shape);
  return s;
}

}  // namespace mien::fap
