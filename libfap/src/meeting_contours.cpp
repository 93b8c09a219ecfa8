// Contours whose two halves cross are moved to meet: inner lips (mouth.hpp) and eyelids
// (eyelids.hpp).
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <set>

#include "lip_contours.hpp"
#include "mien/fap/eyelids.hpp"
#include "mien/fap/mouth.hpp"

namespace mien::fap {
namespace {

using detail::contour_frame;
using detail::contour_named;
using detail::ContourFrame;
using detail::first_chain_is_upper;
using detail::place_against;
using detail::polygon;

// Calls visit(contour) for each of the scheme's eye contours ("right_eye", "left_eye") with at
// least 4 points.
template <class Visit>
void for_each_eye(const shape::Scheme& scheme, Visit visit) {
  for (const char* name : {"right_eye", "left_eye"}) {
    const shape::Contour* eye = contour_named(scheme, name);
    if (eye && eye->points.size() >= 4) visit(*eye);
  }
}

}  // namespace

shape::Shape uncross_inner_lips(const shape::Scheme& scheme, const shape::Shape& s) {
  const shape::Contour* inner = contour_named(scheme, "inner_lips");
  if (!inner || inner->points.size() < 4) return s;
  const ContourFrame f = contour_frame(s, inner->points);
  if (f.chain1.empty() || f.chain2.empty()) return s;
  const bool first_is_upper = first_chain_is_upper(f, s, contour_named(scheme, "outer_lips"));
  const std::vector<int>& upper = first_is_upper ? f.chain1 : f.chain2;
  const std::vector<int>& lower = first_is_upper ? f.chain2 : f.chain1;
  // Both lips are read from `s`: a crossing point of either meets the other halfway.
  shape::Shape out = s;
  place_against(
      f, upper, lower, [](double v, double o) { return v > o ? 0.5 * (v + o) : v; }, out);
  place_against(
      f, lower, upper, [](double v, double o) { return v < o ? 0.5 * (v + o) : v; }, out);
  return out;
}

shape::Shape narrow_inner_lips(const shape::Scheme& scheme, const shape::Shape& s, double keep) {
  const shape::Contour* inner = contour_named(scheme, "inner_lips");
  if (!inner || inner->points.size() < 4) return s;
  const ContourFrame f = contour_frame(s, inner->points);
  if (f.chain1.empty() || f.chain2.empty()) return s;
  keep = std::clamp(keep, 0.0, 1.0);
  // Both chains are read from `s`; each point moves towards the midline at its own u.
  shape::Shape out = s;
  const auto towards_mid = [keep](double v, double o) {
    return 0.5 * (v + o) + keep * 0.5 * (v - o);
  };
  place_against(f, f.chain1, f.chain2, towards_mid, out);
  place_against(f, f.chain2, f.chain1, towards_mid, out);
  return out;
}

shape::Shape close_crossing_lids(const shape::Scheme& scheme, const shape::Shape& neutral,
                                 const shape::Shape& target) {
  shape::Shape out = target;
  for_each_eye(scheme, [&](const shape::Contour& eye) {
    // Corners and which chain is the upper lid from the neutral shape, where the eye is open.
    const ContourFrame open = contour_frame(neutral, eye.points);
    if (open.chain1.empty() || open.chain2.empty()) return;
    const bool first_is_upper = open.mean_v(open.chain1) < open.mean_v(open.chain2);
    const ContourFrame f = contour_frame(target, eye.points, open.a, open.b);
    const std::vector<int>& upper = first_is_upper ? f.chain1 : f.chain2;
    const std::vector<int>& lower = first_is_upper ? f.chain2 : f.chain1;
    place_against(
        f, upper, lower, [](double v, double o) { return std::min(v, o - kLidGap); }, out);
    // The lower lid against the upper lid as it now is.
    const shape::Shape upper_done = out;
    const ContourFrame g = contour_frame(upper_done, eye.points, open.a, open.b);
    place_against(
        g, lower, upper, [](double v, double o) { return std::max(v, o + kLidGap); }, out);
  });
  return out;
}

bool keeps_eye_contours(const Mesh& mesh, const shape::Scheme& scheme) {
  std::set<std::pair<int, int>> edges;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  bool kept = true;
  for_each_eye(scheme, [&](const shape::Contour& eye) {
    const auto& p = eye.points;
    for (size_t k = 0; k < p.size(); ++k)
      kept = kept && edges.count(std::minmax(p[k], p[(k + 1) % p.size()])) > 0;
  });
  return kept;
}

shape::Shape meshing_shape(const shape::Scheme& scheme, const shape::Shape& neutral,
                           const shape::Shape& target) {
  shape::Shape out = target;
  for_each_eye(scheme, [&](const shape::Contour& eye) {
    const double opening = std::abs(cv::contourArea(polygon(target, eye)));
    if (opening >= std::abs(cv::contourArea(polygon(neutral, eye)))) return;
    for (int i : eye.points) out.set(i, neutral.x(i), neutral.y(i));
  });
  return out;
}

}  // namespace mien::fap
