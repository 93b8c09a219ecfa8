#include "mien/fap/mouth.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mien/fap/warp.hpp"

namespace mien::fap {
namespace {

// Interior colour of an open neutral mouth is used above this area (px^2).
constexpr double kOpenNeutralArea = 30.0;

const shape::Contour* contour_named(const shape::Scheme& s, const std::string& name) {
  for (const auto& c : s.contours)
    if (c.name == name) return &c;
  return nullptr;
}

std::vector<cv::Point2f> polygon(const shape::Shape& s, const shape::Contour& c) {
  std::vector<cv::Point2f> p;
  for (int i : c.points) p.emplace_back(float(s.x(i)), float(s.y(i)));
  return p;
}

// Polygon in 4-bit fixed point relative to `offset`, for fillPoly.
std::vector<std::vector<cv::Point>> fixed(const std::vector<cv::Point2f>& p, cv::Point2f offset) {
  std::vector<cv::Point> out;
  for (const auto& q : p)
    out.emplace_back(int(std::lround((q.x - offset.x) * 16)),
                     int(std::lround((q.y - offset.y) * 16)));
  return {out};
}

// Per-channel median of the masked pixels.
cv::Scalar median_colour(const cv::Mat& image, const cv::Mat& mask) {
  std::vector<std::vector<uchar>> values(image.channels());
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      if (!mask.at<uchar>(y, x)) continue;
      const uchar* px = image.ptr<uchar>(y) + x * image.channels();
      for (int c = 0; c < image.channels(); ++c) values[c].push_back(px[c]);
    }
  cv::Scalar m;
  for (int c = 0; c < image.channels() && !values[c].empty(); ++c) {
    auto mid = values[c].begin() + values[c].size() / 2;
    std::nth_element(values[c].begin(), mid, values[c].end());
    m[c] = *mid;
  }
  return m;
}

// An open neutral mouth's inside differs from the lip tone by more than this (BGR distance).
constexpr double kLipColourDistance = 40.0;
// Teeth are brighter than the lips: by more than this in luma (8-bit units).
constexpr double kTeethLumaMargin = 35.0;
// A neutral mouth with at least this fraction of teeth inside its outer lip contour is open.
constexpr double kTeethFraction = 0.12;

double luma(const cv::Scalar& c, int channels) {
  return channels == 3 ? 0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2] : c[0];
}

// Brighter than the lip tone by kTeethLumaMargin at `q`.
bool looks_like_teeth(const cv::Mat& image, cv::Point2f q, const cv::Scalar& lip_tone) {
  const int x = std::clamp(int(std::lround(q.x)), 0, image.cols - 1);
  const int y = std::clamp(int(std::lround(q.y)), 0, image.rows - 1);
  const uchar* px = image.ptr<uchar>(y) + x * image.channels();
  cv::Scalar c;
  for (int k = 0; k < image.channels(); ++k) c[k] = px[k];
  return luma(c, image.channels()) > luma(lip_tone, image.channels()) + kTeethLumaMargin;
}

bool inside_triangle(const cv::Point2d& p, const cv::Point2d& a, const cv::Point2d& b,
                     const cv::Point2d& c) {
  const double d1 = signed_area2(p, a, b), d2 = signed_area2(p, b, c), d3 = signed_area2(p, c, a);
  const bool neg = d1 < 0 || d2 < 0 || d3<0, pos = d1> 0 || d2 > 0 || d3 > 0;
  return !(neg && pos);
}

}  // namespace

MouthFill fill_open_mouth(cv::Mat& warped, const cv::Mat& photo, const Mesh& mesh,
                          const shape::Scheme& scheme, const shape::Shape& neutral,
                          const shape::Shape& expressed) {
  MouthFill r;
  const shape::Contour* inner = contour_named(scheme, "inner_lips");
  const shape::Contour* outer = contour_named(scheme, "outer_lips");
  if (!inner || warped.empty()) return r;
  const auto open_poly = polygon(expressed, *inner);
  const auto neutral_poly = polygon(neutral, *inner);
  r.neutral_area = std::abs(cv::contourArea(neutral_poly));
  r.expression_area = std::abs(cv::contourArea(open_poly));
  if (r.expression_area < 4.0 || r.expression_area <= r.neutral_area) return r;

  const auto lips = outer ? polygon(expressed, *outer) : open_poly;
  cv::Rect box = cv::boundingRect(lips);
  const int pad = std::max(4, box.width / 8);
  box = cv::Rect(box.x - pad, box.y - pad, box.width + 2 * pad, box.height + 2 * pad) &
        cv::Rect(0, 0, warped.cols, warped.rows);
  if (box.area() == 0) return r;
  const cv::Point2f offset(float(box.x), float(box.y));
  cv::Mat opening(box.size(), CV_8U, cv::Scalar(0));
  cv::fillPoly(opening, fixed(open_poly, offset), cv::Scalar(255), cv::LINE_8, 4);

  // Which pixels of the opening took their texture from outside the neutral opening.
  const auto to = moved_vertices(mesh, expressed);
  const auto affines = triangle_affines(mesh, mesh.vertices, to);
  std::vector<int> near;  // triangles overlapping the box
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (int v : mesh.triangles[t]) {
      x0 = std::min(x0, to[v].x), x1 = std::max(x1, to[v].x);
      y0 = std::min(y0, to[v].y), y1 = std::max(y1, to[v].y);
    }
    if (x1 >= box.x && x0 <= box.x + box.width && y1 >= box.y && y0 <= box.y + box.height)
      near.push_back(int(t));
  }
  // The lip tone: the median colour just inside the neutral outer lip contour (15% of the way to
  // the mouth's centre, 3x3 px each), which is lip even when teeth show and the inner-lip points
  // were placed together over them.
  // The neutral mouth's masks live in the box of its lips (not in photo-sized images).
  const auto neutral_lips = outer ? polygon(neutral, *outer) : neutral_poly;
  const cv::Rect nb = cv::boundingRect(neutral_lips);
  const cv::Rect nbox = cv::Rect(nb.x - 2, nb.y - 2, nb.width + 4, nb.height + 4) &
                        cv::Rect(0, 0, photo.cols, photo.rows);
  if (nbox.area() == 0) return r;
  const cv::Point2f noff(float(nbox.x), float(nbox.y));
  const cv::Mat neutral_mouth = photo(nbox);
  cv::Scalar lip_tone;
  if (outer) {
    Eigen::RowVector2d centre(0, 0);
    for (int k : outer->points) centre += neutral.points().row(k);
    centre /= double(outer->points.size());
    cv::Mat spots(nbox.size(), CV_8U, cv::Scalar(0));
    for (int k : outer->points) {
      const Eigen::RowVector2d q =
          neutral.points().row(k) + 0.15 * (centre - neutral.points().row(k));
      cv::rectangle(spots,
                    cv::Rect(int(std::lround(q.x())) - 1 - nbox.x,
                             int(std::lround(q.y())) - 1 - nbox.y, 3, 3),
                    cv::Scalar(255), cv::FILLED);
    }
    lip_tone = median_colour(neutral_mouth, spots);
  }
  // Open or closed: an inner-lip polygon of some area whose inside looks like the lips is a
  // closed mouth with imprecise inner-lip points (the ASM places them apart on closed mouths too).
  bool neutral_open = r.neutral_area >= kOpenNeutralArea;
  if (neutral_open && outer) {
    cv::Mat inside(nbox.size(), CV_8U, cv::Scalar(0));
    cv::fillPoly(inside, fixed(neutral_poly, noff), cv::Scalar(255), cv::LINE_8, 4);
    const cv::Scalar interior = cv::mean(neutral_mouth, inside);
    double d2 = 0;
    for (int c = 0; c < photo.channels(); ++c) d2 += std::pow(interior[c] - lip_tone[c], 2);
    neutral_open = d2 > kLipColourDistance * kLipColourDistance;
  }
  r.cavity = !neutral_open;
  cv::Mat stretched(box.size(), CV_8U, cv::Scalar(0));
  int candidates = 0;
  for (int y = 0; y < box.height; ++y) {
    const uchar* o = opening.ptr<uchar>(y);
    uchar* s = stretched.ptr<uchar>(y);
    for (int x = 0; x < box.width; ++x) {
      if (!o[x]) continue;
      const cv::Point2d p(x + box.x, y + box.y);
      for (int t : near) {
        const auto& tri = mesh.triangles[t];
        if (!inside_triangle(p, to[tri[0]], to[tri[1]], to[tri[2]])) continue;
        const cv::Matx23d& a = affines[t];
        const cv::Point2f q(float(a(0, 0) * p.x + a(0, 1) * p.y + a(0, 2)),
                            float(a(1, 0) * p.x + a(1, 1) * p.y + a(1, 2)));
        const bool from_opening =
            neutral_open && cv::pointPolygonTest(neutral_poly, q, true) >= 0.5;
        if (!from_opening) {
          s[x] = 255;
          ++candidates;
        }
        break;
      }
    }
  }
  if (candidates == 0) return r;
  // A neutral mouth that shows teeth although its inner-lip points were placed together (the
  // ASM does that on smiling photos) is open: its warped texture, teeth, is the better picture and
  // stays. The decision is for the whole mouth: made per pixel it leaves holes.
  if (outer) {
    cv::Mat lips_area(nbox.size(), CV_8U, cv::Scalar(0));
    cv::fillPoly(lips_area, fixed(neutral_lips, noff), cv::Scalar(255), cv::LINE_8, 4);
    int area = 0, teeth = 0;
    for (int y = 0; y < nbox.height; ++y)
      for (int x = 0; x < nbox.width; ++x) {
        if (!lips_area.at<uchar>(y, x)) continue;
        ++area;
        if (looks_like_teeth(neutral_mouth, cv::Point2f(float(x), float(y)), lip_tone)) ++teeth;
      }
    r.teeth_fraction = area > 0 ? double(teeth) / area : 0.0;
    if (r.teeth_fraction >= kTeethFraction) return r;
  }
  r.shaded_pixels = cv::countNonZero(stretched);
  if (r.shaded_pixels == 0) return r;

  // The fill tone: the neutral opening's own colour, or a dark tone of the lips.
  cv::Scalar tone;
  if (!r.cavity) {
    cv::Mat m(box.size(), CV_8U, cv::Scalar(0));
    cv::fillPoly(m, fixed(neutral_poly, offset), cv::Scalar(255), cv::LINE_8, 4);
    tone = cv::mean(photo(box), m);
  } else {
    cv::Mat lip_mask(box.size(), CV_8U, cv::Scalar(0));
    cv::fillPoly(lip_mask, fixed(lips, offset), cv::Scalar(255), cv::LINE_8, 4);
    lip_mask.setTo(0, opening);
    tone = cv::countNonZero(lip_mask) > 0 ? cv::mean(warped(box), lip_mask)
                                          : cv::mean(warped(box), opening);
  }
  // Depth inside the opening: 0 at the lips, 1 in the middle.
  cv::Mat dist;
  cv::distanceTransform(opening, dist, cv::DIST_L2, 3);
  double max_dist = 0;
  cv::minMaxLoc(dist, nullptr, &max_dist);
  cv::Mat alpha;
  stretched.convertTo(alpha, CV_32F, 1.0 / 255);
  cv::GaussianBlur(alpha, alpha, cv::Size(), std::max(0.7, 0.12 * max_dist));
  alpha = cv::min(alpha * 1.5, 1.0);
  const int channels = warped.channels();
  for (int y = 0; y < box.height; ++y) {
    uchar* px = warped.ptr<uchar>(y + box.y) + box.x * channels;
    const float* a = alpha.ptr<float>(y);
    const float* d = dist.ptr<float>(y);
    for (int x = 0; x < box.width; ++x) {
      if (a[x] <= 0.f) continue;
      const double depth = max_dist > 0 ? std::min(1.0, d[x] / max_dist) : 1.0;
      // A cavity darkens to a sixth of the lip tone in its middle; an open mouth's own colour is
      // shaded gently towards the middle.
      const double shade = r.cavity ? 0.30 - 0.14 * depth : 1.0 - 0.25 * depth;
      for (int c = 0; c < channels; ++c) {
        uchar& v = px[x * channels + c];
        v = cv::saturate_cast<uchar>((1 - a[x]) * v + a[x] * tone[c] * shade);
      }
    }
  }
  r.applied = true;
  return r;
}

shape::Shape uncross_inner_lips(const shape::Scheme& scheme, const shape::Shape& s) {
  const shape::Contour* inner = contour_named(scheme, "inner_lips");
  if (!inner || inner->points.size() < 4) return s;
  const auto& idx = inner->points;
  const int n = int(idx.size());
  // The mouth frame: u along the corners (the contour's extreme points along the mouth), v across.
  int a = 0, b = 0;
  double best = -1;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double d = (s.points().row(idx[i]) - s.points().row(idx[j])).squaredNorm();
      if (d > best) best = d, a = i, b = j;
    }
  const Eigen::RowVector2d o = s.points().row(idx[a]);
  const Eigen::RowVector2d u = (s.points().row(idx[b]) - o).normalized();
  const Eigen::RowVector2d v(-u.y(), u.x());
  auto uv = [&](int k) {
    const Eigen::RowVector2d d = s.points().row(idx[k]) - o;
    return Eigen::Vector2d(d.dot(u), d.dot(v));
  };
  // The two chains between the corners, each as (u, v) points sorted by u.
  std::vector<int> chain1, chain2;
  for (int k = (a + 1) % n; k != b; k = (k + 1) % n) chain1.push_back(k);
  for (int k = (b + 1) % n; k != a; k = (k + 1) % n) chain2.push_back(k);
  if (chain1.empty() || chain2.empty()) return s;
  auto mean_v = [&](const std::vector<int>& c) {
    double m = 0;
    for (int k : c) m += uv(k).y();
    return m / c.size();
  };
  // v at `at` along a chain, the corners closing it at v = 0.
  auto v_of = [&](const std::vector<int>& c, double at) {
    std::vector<Eigen::Vector2d> p = {{0.0, 0.0}, uv(b)};
    p[1].y() = 0.0;
    for (int k : c) p.push_back(uv(k));
    std::sort(p.begin(), p.end(), [](const auto& l, const auto& r) { return l.x() < r.x(); });
    for (size_t i = 1; i < p.size(); ++i) {
      if (at <= p[i].x()) {
        const double span = p[i].x() - p[i - 1].x();
        const double t = span > 1e-12 ? (at - p[i - 1].x()) / span : 0.0;
        return p[i - 1].y() + t * (p[i].y() - p[i - 1].y());
      }
    }
    return p.back().y();
  };
  // Which chain is the upper lip cannot be read from the inner points themselves (crossed, they
  // may lie the wrong way round). The outer lips, whose halves are well apart, tell which way
  // round the contours run: the scheme lists both in the same rotational direction. Without them,
  // the chain on the negative-v side (v points down the face for a level mouth).
  bool first_is_upper = mean_v(chain1) < mean_v(chain2);
  if (const shape::Contour* outer = contour_named(scheme, "outer_lips")) {
    const auto& op = outer->points;
    const int m = int(op.size());
    int left = 0, right = 0;
    for (int k = 0; k < m; ++k) {
      const double pu = (s.points().row(op[k]) - o).dot(u);
      if (pu < (s.points().row(op[left]) - o).dot(u)) left = k;
      if (pu > (s.points().row(op[right]) - o).dot(u)) right = k;
    }
    double forward_v = 0;  // mean v of the outer chain from its left corner onwards
    int count = 0;
    for (int k = (left + 1) % m; k != right; k = (k + 1) % m)
      forward_v += (s.points().row(op[k]) - o).dot(v), ++count;
    if (count > 0 && left != right) {
      const bool forward_is_upper = forward_v / count < 0;
      // chain1 runs forward from corner a; it starts at the left corner when a's u is smaller.
      const bool a_is_left = uv(a).x() < uv(b).x();
      first_is_upper = (a_is_left == forward_is_upper);
    }
  }
  const std::vector<int>& upper = first_is_upper ? chain1 : chain2;
  const std::vector<int>& lower = first_is_upper ? chain2 : chain1;
  shape::Shape out = s;
  auto move = [&](int k, double new_v) {
    const Eigen::Vector2d p = uv(k);
    const Eigen::RowVector2d q = o + p.x() * u + new_v * v;
    out.set(idx[k], q.x(), q.y());
  };
  for (int k : upper) {
    const Eigen::Vector2d p = uv(k);
    const double other = v_of(lower, p.x());
    if (p.y() > other) move(k, 0.5 * (p.y() + other));
  }
  for (int k : lower) {
    const Eigen::Vector2d p = uv(k);
    const double other = v_of(upper, p.x());
    if (p.y() < other) move(k, 0.5 * (p.y() + other));
  }
  return out;
}

}  // namespace mien::fap
