// Learning expression textures (texture_learn.hpp).
#include "mien/fap/texture_learn.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

#include "grey_float.hpp"
#include "lip_contours.hpp"
#include "mien/core/error.hpp"
#include "mien/core/parallel.hpp"
#include "mien/fap/mesh.hpp"
#include "mien/fap/mu.hpp"
#include "mien/fap/warp.hpp"

namespace mien::fap {
namespace {

using detail::grey_float;

using detail::contour_named;
using detail::polygon;

// Added to both lumas before the ratio, so that dark pixels (pupils, nostrils) do not give
// unbounded ratios from noise.
constexpr double kLumaOffset = 8.0;
// An interior is learned from at least this many open mouths (fewer give a single person's teeth).
constexpr int kMinOpenMouths = 3;
// The shrinkage of the mean ratio weighs its squared standard error by this: 4 keeps a change
// about two standard errors from 0 at 1/2 of its strength.
constexpr double kShrinkWeight = 4.0;
// A texture pixel takes the mean ratio where at least this share of the pairs covered it.
constexpr double kMinCoverage = 0.5;
// The ratio fades to 0 over about this many texture pixels inside the face hull's border (the
// hull is the landmarks', its top the brows: a hard edge there shows on the forehead) and around
// the inner lips (where the interior takes over).
constexpr double kFeather = 8.0;
constexpr double kLipFeather = 3.0;

// The triangles of a Delaunay mesh of `points` (texture pixels) whose vertices are all landmarks.
std::vector<std::array<int, 3>> canvas_triangles(const std::vector<cv::Point2d>& points,
                                                 cv::Size size) {
  shape::Points p(int(points.size()), 2);
  for (size_t i = 0; i < points.size(); ++i) p(int(i), 0) = points[i].x, p(int(i), 1) = points[i].y;
  const shape::Shape s(p);
  return landmark_triangles(build_mesh(s, size, MeshOptions{}, &s));
}

// The photo cut to the face and smoothed against aliasing when the texture frame is much smaller
// than the photo, with the landmarks in the cut's coordinates.
struct FacePatch {
  cv::Mat image;  // 8-bit, the photo's channels
  std::vector<cv::Point2d> points;
};

FacePatch face_patch(const shape::Scheme& scheme, const TexturePhoto& p, double frame_scale) {
  const cv::Rect2d b = p.shape.bounding_box();
  const double pad = 0.25 * std::max(b.width, b.height);
  const cv::Rect box =
      cv::Rect(int(std::floor(b.x - pad)), int(std::floor(b.y - pad)),
               int(std::ceil(b.width + 2 * pad)), int(std::ceil(b.height + 2 * pad))) &
      cv::Rect(0, 0, p.photo.cols, p.photo.rows);
  if (box.area() == 0) throw InvalidArgument("learn_textures: a face lies outside its photo");
  FacePatch f;
  const auto& c = scheme.outer_eye_corners;
  const double eyes = cv::norm(p.shape.point(c[0]) - p.shape.point(c[1]));
  const double shrink = eyes / (100.0 * frame_scale);
  if (shrink > 1.5) {
    cv::GaussianBlur(p.photo(box), f.image, cv::Size(), 0.4 * shrink);
  } else {
    f.image = p.photo(box);
  }
  for (int i = 0; i < p.shape.size(); ++i)
    f.points.push_back(p.shape.point(i) - cv::Point2d(box.tl()));
  return f;
}

double median_of(const cv::Mat& values, const cv::Mat& mask) {
  std::vector<float> v;
  for (int y = 0; y < values.rows; ++y)
    for (int x = 0; x < values.cols; ++x)
      if (mask.at<uchar>(y, x)) v.push_back(values.at<float>(y, x));
  if (v.empty()) return 0.0;
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double polygon_area(const shape::Shape& s, const shape::Contour* c) {
  return c ? std::abs(cv::contourArea(polygon(s, *c))) : 0.0;
}

// What one pair gives: its log ratio where both photos cover the frame, and its interior.
struct PairTexture {
  cv::Mat log_ratio, valid;  // frame-sized CV_32F, CV_8U
  cv::Mat interior;          // interior_box-sized CV_32FC3, empty when the mouth is closed
};

// The canonical expression shape in texture pixels, its triangles, masks and interior box.
struct Canvas {
  std::vector<cv::Point2d> points;
  std::vector<std::array<int, 3>> triangles;
  cv::Mat face;       // CV_8U: inside the hull of the canonical shape
  cv::Mat weight;     // CV_32F: the ratio's feathered support (face, minus the inner lips)
  cv::Rect interior;  // the box of the canonical inner lips (empty without the contour)
};

Canvas make_canvas(const FapTable& table, const ExpressionTable& e, const TextureFrame& frame) {
  Canvas c;
  const shape::Shape canonical = canonical_expression(table, e);
  c.points = frame.to_pixels(canonical);
  c.triangles = canvas_triangles(c.points, frame.size);
  std::vector<cv::Point> pts, hull;
  for (const auto& p : c.points) pts.emplace_back(int(std::lround(p.x)), int(std::lround(p.y)));
  cv::convexHull(pts, hull);
  c.face = cv::Mat(frame.size, CV_8U, cv::Scalar(0));
  cv::fillConvexPoly(c.face, hull, cv::Scalar(255));
  cv::Mat inside;
  cv::erode(c.face, inside, cv::Mat(), cv::Point(-1, -1), int(kFeather));
  inside.convertTo(c.weight, CV_32F, 1.0 / 255);
  cv::GaussianBlur(c.weight, c.weight, cv::Size(), kFeather / 2);
  if (const shape::Contour* inner = contour_named(table.scheme, "inner_lips")) {
    std::vector<cv::Point> lips;
    for (int k : inner->points)
      lips.emplace_back(int(std::lround(c.points[k].x)), int(std::lround(c.points[k].y)));
    cv::Mat mouth(frame.size, CV_8U, cv::Scalar(0));
    cv::fillPoly(mouth, std::vector<std::vector<cv::Point>>{lips}, cv::Scalar(255));
    cv::dilate(mouth, mouth, cv::Mat(), cv::Point(-1, -1), 2);
    cv::Mat m;
    mouth.convertTo(m, CV_32F, 1.0 / 255);
    cv::GaussianBlur(m, m, cv::Size(), kLipFeather / 2);
    c.weight = c.weight.mul(1.0 - cv::min(m * 2.0, 1.0));
    c.interior = (cv::boundingRect(lips) + cv::Size(6, 6) - cv::Point(3, 3)) &
                 cv::Rect(0, 0, frame.size.width, frame.size.height);
  }
  return c;
}

PairTexture pair_texture(const FapTable& table, const Canvas& canvas, const TextureFrame& frame,
                         const TexturePhoto& neutral, const TexturePhoto& expressed,
                         const TextureLearnOptions& options) {
  const FacePatch n = face_patch(table.scheme, neutral, frame.scale);
  const FacePatch x = face_patch(table.scheme, expressed, frame.scale);
  const cv::Rect all(0, 0, frame.size.width, frame.size.height);
  const FrameWarp wn = warp_between_frames(n.image, canvas.triangles, n.points, canvas.points, all);
  const FrameWarp wx = warp_between_frames(x.image, canvas.triangles, x.points, canvas.points, all);
  PairTexture t;
  cv::Mat ln, lx;
  cv::log(grey_float(wn.image) + kLumaOffset, ln);
  cv::log(grey_float(wx.image) + kLumaOffset, lx);
  t.log_ratio = lx - ln;
  t.valid = wn.covered & wx.covered & canvas.face;
  t.log_ratio -= median_of(t.log_ratio, t.valid);  // a change of lighting is not the expression's
  t.log_ratio.setTo(0, ~t.valid);
  const shape::Contour* inner = contour_named(table.scheme, "inner_lips");
  const shape::Contour* outer = contour_named(table.scheme, "outer_lips");
  const double outer_area = polygon_area(expressed.shape, outer);
  if (canvas.interior.area() > 0 && outer_area > 0 &&
      polygon_area(expressed.shape, inner) >= options.open_mouth * outer_area) {
    cv::Mat colour;
    if (wx.image.channels() >= 3) {
      wx.image(canvas.interior).convertTo(colour, CV_32FC3);
    } else {
      cv::Mat g;
      cv::cvtColor(wx.image(canvas.interior), g, cv::COLOR_GRAY2BGR);
      g.convertTo(colour, CV_32FC3);
    }
    // Relative to the neutral photo's eye whites, channel by channel (kEyeWhiteColour).
    const cv::Scalar white = eye_white_colour(neutral.photo, table.scheme, neutral.shape);
    cv::divide(
        colour,
        cv::Scalar(std::max(1.0, white[0]), std::max(1.0, white[1]), std::max(1.0, white[2])),
        t.interior);
  }
  return t;
}

// The first of `candidates` (all of the target's size and type) nearest `target` in the L2 norm.
const cv::Mat& nearest(const std::vector<const cv::Mat*>& candidates, const cv::Mat& target) {
  const cv::Mat* best = candidates.front();
  double best_distance = cv::norm(*best, target, cv::NORM_L2SQR);
  for (const cv::Mat* c : candidates) {
    const double d = cv::norm(*c, target, cv::NORM_L2SQR);
    if (d < best_distance) best_distance = d, best = c;
  }
  return *best;
}

ExpressionTexture combine(const std::string& name, const Canvas& canvas, const TextureFrame& frame,
                          const std::vector<PairTexture>& pairs,
                          const TextureLearnOptions& options) {
  ExpressionTexture e;
  e.name = name;
  e.n_pairs = int(pairs.size());
  cv::Mat sum(frame.size, CV_32F, cv::Scalar(0)), sum2 = sum.clone(), count = sum.clone();
  cv::Mat interior;
  std::vector<const cv::Mat*> interiors;
  for (const auto& p : pairs) {  // in a fixed order: the result does not depend on threads
    cv::Mat smooth, v;
    cv::GaussianBlur(p.log_ratio, smooth, cv::Size(), options.ratio_sigma);
    sum += smooth;
    sum2 += smooth.mul(smooth);
    p.valid.convertTo(v, CV_32F, 1.0 / 255);
    count += v;
    if (p.interior.empty()) continue;
    interior = interior.empty() ? p.interior.clone() : interior + p.interior;
    interiors.push_back(&p.interior);
    ++e.n_open;
  }
  const cv::Mat n = cv::max(count, 1.0);
  cv::Mat mean = sum / n;
  // Shrunk towards no change where the pairs disagree (glasses, hair, misplaced landmarks): the
  // mean times m^2 / (m^2 + var / n), so that a change every subject shows stays and noise that
  // a few show fades.
  const cv::Mat var = cv::max(sum2 / n - mean.mul(mean), 0.0);
  const cv::Mat m2 = mean.mul(mean);
  mean = mean.mul(m2 / (m2 + kShrinkWeight * var / n + 1e-12));
  // Where fewer pairs covered the pixel (Yale's photos end above some foreheads), the ratio fades
  // to 0, over half the hull's feather inside the covered part: cut there, the forehead's
  // brightening of a surprise (at its bound of 0.1) ended in a hard straight edge across the
  // brows of a new face. (The whole feather fades the Yale surprise's brows more than it helps:
  // the eyes' held-out figure 0.864 -> 0.874; half of it 0.870; none, a blur alone, left the edge.)
  const cv::Mat covered = count >= kMinCoverage * std::max(1, e.n_pairs);
  cv::Mat coverage;
  cv::erode(covered, coverage, cv::Mat(), cv::Point(-1, -1), int(kFeather / 2));
  coverage.convertTo(coverage, CV_32F, 1.0 / 255);
  cv::GaussianBlur(coverage, coverage, cv::Size(), kFeather / 2);
  // Clamped here for kHard (as every table before 2026-12-22 was). A soft bound is left to the
  // synthesis alone, which bends strength * ratio at every mu: bent here too, a mean between half
  // its bound and the bound was bent twice and applied weaker at mu 1 than it was learned.
  if (options.ratio_bound == RatioBound::kHard)
    mean.forEach<float>([&](float& v, const int*) {
      v = float(
          bounded_log_ratio(v, options.max_darken, options.max_brighten, options.ratio_bound));
    });
  e.log_ratio = mean.mul(canvas.weight).mul(coverage);
  if (e.n_open >= kMinOpenMouths) {
    e.interior_box = canvas.interior;
    e.interior = interior / double(e.n_open);
    if (options.interior == InteriorRule::kMedoid)
      e.interior = nearest(interiors, e.interior).clone();
  }
  return e;
}

}  // namespace

void TextureLearnOptions::validate() const {
  check(scale > 0 && scale <= 8, "TextureLearnOptions", "scale", scale, "(0, 8]");
  check(ratio_sigma >= 0 && ratio_sigma <= 50, "TextureLearnOptions", "ratio_sigma", ratio_sigma,
        "[0, 50]");
  check(max_darken >= 0 && max_darken <= 3, "TextureLearnOptions", "max_darken", max_darken,
        "[0, 3]");
  check(max_brighten >= 0 && max_brighten <= 3, "TextureLearnOptions", "max_brighten", max_brighten,
        "[0, 3]");
  check(open_mouth > 0 && open_mouth < 1, "TextureLearnOptions", "open_mouth", open_mouth,
        "(0, 1)");
  check(threads >= 0, "TextureLearnOptions", "threads", threads, ">= 0");
}

shape::Shape canonical_expression(const FapTable& table, const ExpressionTable& expression) {
  ApplyOptions as_learned;  // the mean face is frontal: its move as the table has it
  as_learned.foreshorten = false;
  return apply_expression(table, expression, table.reference, as_learned);
}

TextureFrame texture_frame_for(const FapTable& table, double scale) {
  constexpr double kMargin = 10.0;
  cv::Rect2d box = table.reference.bounding_box();
  for (const auto& e : table.expressions) box |= canonical_expression(table, e).bounding_box();
  TextureFrame f;
  f.x0 = box.x - kMargin;
  f.y0 = box.y - kMargin;
  f.scale = scale;
  f.size = cv::Size(int(std::ceil((box.width + 2 * kMargin) * scale)),
                    int(std::ceil((box.height + 2 * kMargin) * scale)));
  return f;
}

void learn_textures(FapTable& table, const std::vector<TexturePhoto>& photos,
                    const TextureLearnOptions& options) {
  options.validate();
  for (const auto& p : photos) {
    if (p.shape.size() != table.scheme.n_points || !p.shape.all_finite() || p.photo.empty())
      throw InvalidArgument("learn_textures: subject " + p.subject + " (" + p.expression +
                            ") has no photo or not the scheme's landmarks");
  }
  std::map<std::string, int> neutral;  // the subject's first neutral photo
  for (size_t i = 0; i < photos.size(); ++i)
    if (photos[i].expression == "neutral") neutral.emplace(photos[i].subject, int(i));
  table.textures = TextureModel();
  table.textures.frame = texture_frame_for(table, options.scale);
  table.textures.max_darken = options.max_darken;
  table.textures.max_brighten = options.max_brighten;
  table.textures.ratio_bound = options.ratio_bound;
  table.textures.interior_reference = InteriorReference::kEyeWhiteColour;  // as pair_texture
  const TextureFrame& frame = table.textures.frame;
  for (const auto& e : table.expressions) {
    std::vector<std::pair<int, int>> pairs;
    for (size_t i = 0; i < photos.size(); ++i) {
      const auto n = neutral.find(photos[i].subject);
      if (photos[i].expression == e.name && n != neutral.end())
        pairs.push_back({n->second, int(i)});
    }
    if (pairs.empty()) continue;
    const Canvas canvas = make_canvas(table, e, frame);
    std::vector<PairTexture> textures(pairs.size());
    parallel_for(int(pairs.size()), resolve_threads(options.threads), [&](int k) {
      textures[k] = pair_texture(table, canvas, frame, photos[pairs[k].first],
                                 photos[pairs[k].second], options);
    });
    table.textures.expressions.push_back(combine(e.name, canvas, frame, textures, options));
  }
}

}  // namespace mien::fap
