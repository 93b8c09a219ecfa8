#include "mien/fap/lid_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "lip_contours.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/fap/face_frame.hpp"
#include "mien/fap/image_similarity.hpp"
#include "mien/fap/mesh.hpp"
#include "mien/fap/warp.hpp"

namespace mien::fap {
namespace {

using detail::ContourFrame;
using shape::Shape;

struct Eye {
  const shape::Contour* contour = nullptr;
  int a = 0, b = 0;  // corner positions in the contour (from the neutral, where the eye is open)
  bool first_is_upper = true;
  cv::Rect region;  // the region judged, in the neutral photo
};

std::vector<Eye> eyes_of(const shape::Scheme& scheme, const Shape& neutral, cv::Size size) {
  std::vector<Eye> eyes;
  for (const char* name : {"right_eye", "left_eye"}) {
    const shape::Contour* c = detail::contour_named(scheme, name);
    if (!c || c->points.size() < 4) continue;
    const ContourFrame f = detail::contour_frame(neutral, c->points);
    if (f.chain1.empty() || f.chain2.empty()) continue;
    Eye e;
    e.contour = c;
    e.a = f.a;
    e.b = f.b;
    e.first_is_upper = f.mean_v(f.chain1) < f.mean_v(f.chain2);
    const cv::Rect box = detail::eye_region(neutral, *c, size);
    if (box.empty()) continue;
    e.region = box;
    eyes.push_back(std::move(e));
  }
  return eyes;
}

// The neutral eye moved with the expression's corners (by their mean displacement), its upper lid
// lowered by `upper` of the way to the lower lid and its lower lid raised by `lower` of the way to
// the upper one, written into `out`.
void place_lids(const Eye& e, const Shape& neutral, const Shape& expressed, double upper,
                double lower, Shape& out) {
  const std::vector<int>& idx = e.contour->points;
  const Eigen::RowVector2d shift =
      0.5 * (expressed.points().row(idx[e.a]) - neutral.points().row(idx[e.a]) +
             expressed.points().row(idx[e.b]) - neutral.points().row(idx[e.b]));
  Shape open = neutral;
  for (int i : idx) open.set(i, neutral.x(i) + shift.x(), neutral.y(i) + shift.y());
  for (int i : idx) out.set(i, open.x(i), open.y(i));
  const ContourFrame f = detail::contour_frame(open, idx, e.a, e.b);
  const std::vector<int>& up = e.first_is_upper ? f.chain1 : f.chain2;
  const std::vector<int>& down = e.first_is_upper ? f.chain2 : f.chain1;
  detail::place_against(
      f, up, down, [&](double v, double o) { return v + upper * (o - v); }, out);
  detail::place_against(
      f, down, up, [&](double v, double o) { return v + lower * (o - v); }, out);
}

// The mean distance across the eye between the upper lid's points and the lower lid, in `s`.
double opening(const Eye& e, const Shape& s) {
  const ContourFrame f = detail::contour_frame(s, e.contour->points, e.a, e.b);
  const std::vector<int>& up = e.first_is_upper ? f.chain1 : f.chain2;
  const std::vector<int>& down = e.first_is_upper ? f.chain2 : f.chain1;
  double sum = 0;
  for (int k : up) sum += f.v_of(down, f.uv(k).x()) - f.uv(k).y();
  return sum / double(up.size());
}

struct Pair {
  LoadedSample* expressed;
  const LoadedSample* neutral;
};

std::vector<LidFit> refine_one(const shape::Scheme& scheme, const Pair& p,
                               const LidRefinementOptions& o) {
  const Shape& neutral = *p.neutral->shape;
  const cv::Mat neutral_photo = read_image(p.neutral->sample.image, cv::IMREAD_GRAYSCALE);
  const cv::Mat photo = read_image(p.expressed->sample.image, cv::IMREAD_GRAYSCALE);
  const shape::Similarity to_neutral = rigid_alignment(scheme, *p.expressed->shape, neutral);
  const Shape given = to_neutral.apply(*p.expressed->shape);
  cv::Mat aligned;
  const cv::Matx23d m(to_neutral.a, -to_neutral.b, to_neutral.tx, to_neutral.b, to_neutral.a,
                      to_neutral.ty);
  cv::warpAffine(photo, aligned, m, neutral_photo.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  const std::vector<Eye> eyes = eyes_of(scheme, neutral, neutral_photo.size());
  if (eyes.empty()) return {};
  // Only the eyes' regions are warped and compared: a candidate moves every triangle a little
  // (the given shape is not the neutral), and warping the whole photo 231 times took 1.7 s a 1 MP
  // photo.
  cv::Rect box = eyes.front().region;
  for (const Eye& e : eyes) box |= e.region;
  const cv::Mat real = aligned(box);
  std::vector<cv::Mat> masks;
  for (const Eye& e : eyes) {
    cv::Mat m(box.size(), CV_8U, cv::Scalar(0));
    m(e.region - box.tl()).setTo(255);
    masks.push_back(m);
  }
  const Mesh mesh = build_mesh(neutral, neutral_photo.size());
  auto costs = [&](const Shape& target) {
    const cv::Mat warped = warp_between_frames(neutral_photo, mesh.triangles, mesh.vertices,
                                               moved_vertices(mesh, target), box)
                               .image;
    std::vector<double> c;
    for (const cv::Mat& m : masks) c.push_back(masked_normalised_mad(warped, real, m));
    return c;
  };
  std::vector<LidFit> fits(eyes.size());
  const std::vector<double> given_costs = costs(given);
  for (size_t k = 0; k < eyes.size(); ++k) {
    fits[k].image = p.expressed->sample.image;
    fits[k].expression = p.expressed->sample.expression;
    fits[k].eye = eyes[k].contour->name;
    fits[k].given_cost = given_costs[k];
    fits[k].fitted_cost = 1e300;
    const double open = opening(eyes[k], neutral);
    fits[k].given_opening = open > 0 ? opening(eyes[k], given) / open : 0.0;
  }
  const int nu = int(std::lround(o.max_upper / o.step)),
            nl = int(std::lround(o.max_lower / o.step));
  for (int iu = 0; iu <= nu; ++iu) {
    for (int il = 0; il <= nl; ++il) {
      const double upper = iu * o.step, lower = il * o.step;
      if (upper + lower > 1.0 + 1e-9) continue;
      Shape candidate = given;
      for (const Eye& e : eyes) place_lids(e, neutral, given, upper, lower, candidate);
      const std::vector<double> c = costs(candidate);
      for (size_t k = 0; k < eyes.size(); ++k)
        if (c[k] < fits[k].fitted_cost) {
          fits[k].fitted_cost = c[k];
          fits[k].upper = upper;
          fits[k].lower = lower;
        }
    }
  }
  Shape refined = given;
  for (size_t k = 0; k < eyes.size(); ++k) {
    place_lids(eyes[k], neutral, given, fits[k].upper, fits[k].lower, refined);
    const double open = opening(eyes[k], neutral);
    fits[k].fitted_opening = open > 0 ? opening(eyes[k], refined) / open : 0.0;
  }
  // Back in the photo's own coordinates; only the eyes' points change.
  const Shape back = to_neutral.inverse().apply(refined);
  Shape& out = *p.expressed->shape;
  for (const Eye& e : eyes)
    for (int i : e.contour->points) out.set(i, back.x(i), back.y(i));
  return fits;
}

}  // namespace

void LidRefinementOptions::validate() const {
  const char* w = "LidRefinementOptions";
  mien::check(step > 0 && step <= 0.5, w, "step", step, "(0, 0.5]");
  mien::check(max_upper >= 0 && max_upper <= 1, w, "max_upper", max_upper, "[0, 1]");
  mien::check(max_lower >= 0 && max_lower <= 1, w, "max_lower", max_lower, "[0, 1]");
}

void check_lid_expressions(const std::vector<LoadedSample>& samples,
                           const LidRefinementOptions& options) {
  std::set<std::string> shown;
  for (const auto& s : samples)
    if (s.shape) shown.insert(s.sample.expression);
  for (const auto& e : options.expressions) {
    if (e == "neutral")
      throw InvalidArgument(
          "refine lids: 'neutral' cannot be refined: the other expressions' lids "
          "are placed from it");
    if (shown.count(e)) continue;
    std::string listed;
    for (const auto& x : shown)
      if (x != "neutral") listed += (listed.empty() ? "" : ", ") + x;
    throw InvalidArgument("refine lids: no usable photo shows '" + e +
                          "' (the sets show: " + (listed.empty() ? "no expression" : listed) + ")");
  }
}

std::vector<LidFit> refine_lids(const shape::Scheme& scheme, std::vector<LoadedSample>& samples,
                                const LidRefinementOptions& options, int threads) {
  options.validate();
  const std::set<std::string> chosen(options.expressions.begin(), options.expressions.end());
  std::map<std::string, const LoadedSample*> neutral_of;
  for (const auto& s : samples)
    if (s.shape && s.sample.expression == "neutral" && !neutral_of.count(s.sample.subject))
      neutral_of[s.sample.subject] = &s;
  std::vector<Pair> pairs;
  for (auto& s : samples) {
    if (!s.shape || !chosen.count(s.sample.expression)) continue;
    const auto n = neutral_of.find(s.sample.subject);
    if (n != neutral_of.end()) pairs.push_back({&s, n->second});
  }
  std::vector<std::vector<LidFit>> per(pairs.size());
  parallel_for(int(pairs.size()), resolve_threads(threads),
               [&](int i) { per[i] = refine_one(scheme, pairs[i], options); });
  std::vector<LidFit> fits;
  for (auto& p : per) fits.insert(fits.end(), p.begin(), p.end());
  return fits;
}

}  // namespace mien::fap
