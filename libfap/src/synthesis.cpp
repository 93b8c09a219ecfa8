#include "mien/fap/synthesis.hpp"

#include <algorithm>

#include "mien/core/error.hpp"
#include "mien/fap/eye_skin.hpp"
#include "mien/fap/eyelids.hpp"
#include "mien/fap/texture_apply.hpp"
#include "mien/fap/warp.hpp"

namespace mien::fap {

std::vector<std::pair<int, double>> limited_points(const Synthesis& s) {
  std::vector<std::pair<int, double>> out;
  for (size_t i = 0; i < s.fraction.size(); ++i)
    if (s.fraction[i] < 1.0) out.push_back({int(i), s.fraction[i]});
  return out;
}

Synthesis plan_expression(cv::Size image, const shape::Scheme& scheme, const shape::Shape& neutral,
                          const shape::Shape& target, const SynthesisOptions& options) {
  if (neutral.size() != scheme.n_points || target.size() != scheme.n_points)
    throw InvalidArgument("plan_expression: the shapes do not have the scheme's points");
  Synthesis s;
  // Crossed inner lips would fold the lip triangles of any opening move: let them meet instead,
  // and carry the same correction to the target.
  s.neutral = uncross_inner_lips(scheme, neutral);
  // Lids closed past each other would turn the eye inside out: they meet instead.
  const shape::Shape target_fixed = close_crossing_lids(
      scheme, s.neutral,
      shape::Shape(shape::Points(target.points() + (s.neutral.points() - neutral.points()))));
  // Triangles inside the inner lips are shaded over when the mouth is filled: their folds do not
  // count.
  auto ignored = [&](const Mesh& m) {
    std::vector<char> ignore;
    if (options.fill_mouth) {
      for (const auto& c : scheme.contours)
        if (c.name == "inner_lips") ignore = triangles_within(m, c.points);
    }
    return ignore;
  };
  auto folds = [&](const Mesh& m) {
    const std::vector<char> ignore = ignored(m);
    return int(
        folded_triangles(m, moved_vertices(m, target_fixed), ignore.empty() ? nullptr : &ignore)
            .size());
  };
  s.mesh = build_mesh(s.neutral, image, options.mesh, &target_fixed);
  s.topology = target_fixed;
  // A closing eye is meshed on its open shape where the closed one's mesh cuts across the lids
  // or folds more (eyelids.hpp).
  const shape::Shape open_eyes = meshing_shape(scheme, s.neutral, target_fixed);
  if (open_eyes.points() != target_fixed.points()) {
    Mesh other = build_mesh(s.neutral, image, options.mesh, &open_eyes);
    if (!keeps_eye_contours(s.mesh, scheme) || folds(other) < folds(s.mesh)) {
      s.mesh = std::move(other);
      s.topology = open_eyes;
    }
  }
  const Mesh& mesh = s.mesh;
  const std::vector<char> ignore = ignored(mesh);
  const std::vector<char>* skip = ignore.empty() ? nullptr : &ignore;
  const auto requested = moved_vertices(mesh, target_fixed);
  s.folded = int(folded_triangles(mesh, requested, skip).size());
  s.fraction.assign(scheme.n_points, 1.0);
  if (s.folded > 0 && options.fold_limit == FoldLimit::kGlobal) {
    s.fraction.assign(scheme.n_points, largest_unfolded_step(mesh, requested, skip));
  } else if (s.folded > 0 && options.fold_limit == FoldLimit::kLocal) {
    const std::vector<double> f = local_move_fractions(mesh, requested, skip);
    s.fraction.assign(f.begin(), f.begin() + scheme.n_points);
  }
  s.shape = target_fixed;
  for (int i = 0; i < scheme.n_points; ++i) {
    const double f = s.fraction[i];
    s.step = std::min(s.step, f);
    if (f < 1.0)
      s.shape.set(i, s.neutral.x(i) + f * (target_fixed.x(i) - s.neutral.x(i)),
                  s.neutral.y(i) + f * (target_fixed.y(i) - s.neutral.y(i)));
  }
  return s;
}

namespace {

// The landmarks' mesh with the eye-skin points added (eye_skin.hpp), triangulated on the
// expression with its closing eyes open (as eyelids.hpp meshes them), and the vertices it warps
// to; false where the scheme has no such points or the finer mesh would fold any triangle (the
// fold limit has already made the landmarks' mesh keep all of its own).
bool eye_skin_mesh(cv::Size image, const shape::Scheme& scheme, const Synthesis& s,
                   const SynthesisOptions& options, Mesh& mesh, std::vector<cv::Point2d>& to) {
  const std::vector<cv::Point2d> extra = eye_skin_points(scheme, s.neutral);
  if (extra.empty()) return false;
  const shape::Shape open = meshing_shape(scheme, s.neutral, s.topology);
  const shape::Shape topology = with_points(open, move_eye_skin(scheme, s.neutral, open));
  mesh = build_mesh(with_points(s.neutral, extra), image, options.mesh, &topology);
  to = moved_vertices(mesh, with_points(s.shape, move_eye_skin(scheme, s.neutral, s.shape)));
  std::vector<char> ignore;
  if (options.fill_mouth)
    for (const auto& c : scheme.contours)
      if (c.name == "inner_lips") ignore = triangles_within(mesh, c.points);
  return folded_triangles(mesh, to, ignore.empty() ? nullptr : &ignore).empty();
}

}  // namespace

Synthesis synthesise_expression(const cv::Mat& photo, const shape::Scheme& scheme,
                                const shape::Shape& neutral, const shape::Shape& target,
                                const SynthesisOptions& options, const TextureRequest* texture) {
  Synthesis s = plan_expression(photo.size(), scheme, neutral, target, options);
  Mesh fine;
  std::vector<cv::Point2d> fine_to;
  s.eye_skin = options.eye_skin && eye_skin_mesh(photo.size(), scheme, s, options, fine, fine_to);
  WarpResult w = s.eye_skin ? warp_piecewise_affine(photo, fine, fine_to)
                            : warp_piecewise_affine(photo, s.mesh, moved_vertices(s.mesh, s.shape));
  s.moved_triangles = w.moved_triangles;
  s.image = std::move(w.image);
  if (texture) s.ratio_pixels = apply_ratio_image(s.image, s.mesh, s.shape, *texture);
  if (options.fill_mouth)
    s.mouth = fill_open_mouth(s.image, photo, s.mesh, scheme, s.neutral, s.shape, texture);
  return s;
}

}  // namespace mien::fap
