#include "mien/fap/synthesis.hpp"

#include "mien/error.hpp"
#include "mien/fap/warp.hpp"

namespace mien::fap {

Synthesis synthesise_expression(const cv::Mat& photo, const shape::Scheme& scheme,
                                const shape::Shape& neutral, const shape::Shape& target,
                                const SynthesisOptions& options) {
  if (neutral.size() != scheme.n_points || target.size() != scheme.n_points)
    throw InvalidArgument("synthesise_expression: the shapes do not have the scheme's points");
  Synthesis s;
  s.mesh = build_mesh(neutral, photo.size(), options.mesh, &target);
  const Mesh& mesh = s.mesh;
  std::vector<char> ignore;
  if (options.fill_mouth) {
    for (const auto& c : scheme.contours)
      if (c.name == "inner_lips") ignore = triangles_within(mesh, c.points);
  }
  const std::vector<char>* skip = ignore.empty() ? nullptr : &ignore;
  const auto requested = moved_vertices(mesh, target);
  s.folded = int(folded_triangles(mesh, requested, skip).size());
  s.step =
      options.limit_foldover && s.folded > 0 ? largest_unfolded_step(mesh, requested, skip) : 1.0;
  s.shape = target;
  if (s.step < 1.0) {
    shape::Points p = neutral.points() + s.step * (target.points() - neutral.points());
    s.shape = shape::Shape(p);
  }
  WarpResult w = warp_piecewise_affine(photo, mesh, moved_vertices(mesh, s.shape));
  s.moved_triangles = w.moved_triangles;
  s.image = std::move(w.image);
  if (options.fill_mouth) s.mouth = fill_open_mouth(s.image, photo, mesh, scheme, neutral, s.shape);
  return s;
}

}  // namespace mien::fap
