// A scheme's contours (lips, eyes) by name and as polygons, their corners and their frames (along
// the corners and across): shared by the mouth shading, the contours that meet, the textures and
// the warp evaluation. Private to libfap.
#pragma once

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::fap::detail {

inline const shape::Contour* contour_named(const shape::Scheme& s, const std::string& name) {
  for (const auto& c : s.contours)
    if (c.name == name) return &c;
  return nullptr;
}

// The positions (in `idx`) of the two points of s[idx] farthest apart: a lip or eye contour's
// corners. The first such pair in index order; (0, 0) for fewer than two points.
inline std::pair<int, int> farthest_pair(const shape::Shape& s, const std::vector<int>& idx) {
  std::pair<int, int> best{0, 0};
  double far = -1;
  for (size_t i = 0; i < idx.size(); ++i)
    for (size_t j = i + 1; j < idx.size(); ++j) {
      const double d = (s.points().row(idx[i]) - s.points().row(idx[j])).squaredNorm();
      if (d > far) far = d, best = {int(i), int(j)};
    }
  return best;
}

inline std::vector<cv::Point2f> polygon(const shape::Shape& s, const shape::Contour& c) {
  std::vector<cv::Point2f> p;
  for (int i : c.points) p.emplace_back(float(s.x(i)), float(s.y(i)));
  return p;
}

// Polygon in 4-bit fixed point relative to `offset`, for fillPoly(..., shift = 4).
inline std::vector<std::vector<cv::Point>> fixed(const std::vector<cv::Point2f>& p,
                                                 cv::Point2f offset) {
  std::vector<cv::Point> out;
  for (const auto& q : p)
    out.emplace_back(int(std::lround((q.x - offset.x) * 16)),
                     int(std::lround((q.y - offset.y) * 16)));
  return {out};
}

// The frame of a closed contour (inner lips, an eye): o at corner a, u along the corners a -> b
// (the contour's two points farthest apart), v across; and the two chains between the corners.
struct ContourFrame {
  const shape::Shape* s = nullptr;
  const std::vector<int>* idx = nullptr;
  int a = 0, b = 0;
  Eigen::RowVector2d o, u, v;
  std::vector<int> chain1, chain2;  // chain1 runs forward from a to b, chain2 from b to a

  Eigen::Vector2d uv(int k) const {
    const Eigen::RowVector2d d = s->points().row((*idx)[k]) - o;
    return Eigen::Vector2d(d.dot(u), d.dot(v));
  }
  double mean_v(const std::vector<int>& c) const {
    double m = 0;
    for (int k : c) m += uv(k).y();
    return m / c.size();
  }
  // A chain's (u, v) points with the corners closing it at v = 0, sorted along u: what v_of reads.
  std::vector<Eigen::Vector2d> profile(const std::vector<int>& c) const {
    std::vector<Eigen::Vector2d> p = {{0.0, 0.0}, uv(b)};
    p[1].y() = 0.0;
    for (int k : c) p.push_back(uv(k));
    std::sort(p.begin(), p.end(), [](const auto& l, const auto& r) { return l.x() < r.x(); });
    return p;
  }
  // v at `at` along a chain, the corners closing it at v = 0.
  double v_of(const std::vector<int>& c, double at) const { return v_at(profile(c), at); }
  // v at `at` of a profile (linear between its points and before the first, constant beyond the
  // last).
  static double v_at(const std::vector<Eigen::Vector2d>& p, double at) {
    for (size_t i = 1; i < p.size(); ++i) {
      if (at <= p[i].x()) {
        const double span = p[i].x() - p[i - 1].x();
        const double t = span > 1e-12 ? (at - p[i - 1].x()) / span : 0.0;
        return p[i - 1].y() + t * (p[i].y() - p[i - 1].y());
      }
    }
    return p.back().y();
  }
  // v at `at` of a profile along a monotone cubic through its points (Fritsch and Carlson 1980:
  // tangents the mean of the neighbouring secants, zero at a turn, limited so that no span
  // overshoots its ends): the lip's curve, where v_at draws the chords and their corners.
  static double smooth_v_at(const std::vector<Eigen::Vector2d>& p, double at) {
    const size_t n = p.size();
    if (n < 3 || at <= p.front().x() || at >= p.back().x()) return v_at(p, at);
    size_t i = 1;
    while (i < n - 1 && at > p[i].x()) ++i;
    const auto secant = [&](size_t k) {  // of the span k .. k + 1
      const double span = p[k + 1].x() - p[k].x();
      return span > 1e-12 ? (p[k + 1].y() - p[k].y()) / span : 0.0;
    };
    const auto tangent = [&](size_t k) {
      if (k == 0) return secant(0);
      if (k == n - 1) return secant(n - 2);
      const double l = secant(k - 1), r = secant(k);
      return l * r <= 0 ? 0.0 : 0.5 * (l + r);
    };
    const double d = secant(i - 1), h = p[i].x() - p[i - 1].x();
    if (h <= 1e-12) return p[i].y();
    double m0 = tangent(i - 1), m1 = tangent(i);
    if (d == 0) {
      m0 = m1 = 0;
    } else {
      const double a = m0 / d, b = m1 / d, r = a * a + b * b;
      if (a < 0) m0 = 0;
      if (b < 0) m1 = 0;
      if (r > 9) m0 *= 3 / std::sqrt(r), m1 *= 3 / std::sqrt(r);
    }
    const double t = (at - p[i - 1].x()) / h, t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * p[i - 1].y() + (t3 - 2 * t2 + t) * h * m0 +
           (-2 * t3 + 3 * t2) * p[i].y() + (t3 - t2) * h * m1;
  }
};

// The frame with corners a and b (positions in `idx`).
inline ContourFrame contour_frame(const shape::Shape& s, const std::vector<int>& idx, int a,
                                  int b) {
  ContourFrame f;
  f.s = &s;
  f.idx = &idx;
  const int n = int(idx.size());
  f.a = a;
  f.b = b;
  f.o = s.points().row(idx[f.a]);
  f.u = (s.points().row(idx[f.b]) - f.o).normalized();
  f.v = Eigen::RowVector2d(-f.u.y(), f.u.x());
  for (int k = (f.a + 1) % n; k != f.b; k = (k + 1) % n) f.chain1.push_back(k);
  for (int k = (f.b + 1) % n; k != f.a; k = (k + 1) % n) f.chain2.push_back(k);
  return f;
}

// The frame whose corners are the contour's two points farthest apart in `s`.
inline ContourFrame contour_frame(const shape::Shape& s, const std::vector<int>& idx) {
  const auto [a, b] = detail::farthest_pair(s, idx);
  return contour_frame(s, idx, a, b);
}

// The region around one eye that its lids' place is judged on (lid_refinement.cpp) and its
// appearance scored (warp_evaluation.cpp), from the eye's corners alone, which the lids do not
// move: the eye, the lid skin up to below the brow, a little of the cheek below, the corners'
// creases; in shares of the corners' distance w, w / 5 beyond each corner, w / 2 above their
// midpoint and 0.4 w below it. Cut to `size`; empty when that leaves under 16 pixels.
inline cv::Rect eye_region(const shape::Shape& s, const shape::Contour& eye, cv::Size size) {
  const auto [a, b] = farthest_pair(s, eye.points);
  const Eigen::RowVector2d p = s.points().row(eye.points[a]), q = s.points().row(eye.points[b]);
  const double w = (q - p).norm(), cy = 0.5 * (p.y() + q.y());
  const cv::Rect r = cv::Rect(cv::Point(int(std::floor(std::min(p.x(), q.x()) - 0.2 * w)),
                                        int(std::floor(cy - 0.5 * w))),
                              cv::Point(int(std::ceil(std::max(p.x(), q.x()) + 0.2 * w)),
                                        int(std::ceil(cy + 0.4 * w)))) &
                     cv::Rect(cv::Point(0, 0), size);
  return r.area() < 16 ? cv::Rect() : r;
}

// Each point of `moving` (positions in the frame's contour) is given the across-coordinate
// place(its v, the v of the chain `other` at its u), keeping its u, in `out`.
template <class Place>
void place_against(const ContourFrame& f, const std::vector<int>& moving,
                   const std::vector<int>& other, Place place, shape::Shape& out) {
  for (int k : moving) {
    const Eigen::Vector2d p = f.uv(k);
    const double v = place(p.y(), f.v_of(other, p.x()));
    if (v == p.y()) continue;
    const Eigen::RowVector2d q = f.o + p.x() * f.u + v * f.v;
    out.set((*f.idx)[k], q.x(), q.y());
  }
}

// Which chain is the upper lip cannot be read from the inner points themselves (crossed, they
// may lie the wrong way round). The outer lips, whose halves are well apart, tell which way
// round the contours run: the scheme lists both in the same rotational direction. Without them,
// the chain on the negative-v side (v points down the face for a level mouth).
inline bool first_chain_is_upper(const ContourFrame& f, const shape::Shape& s,
                                 const shape::Contour* outer) {
  bool first_is_upper = f.mean_v(f.chain1) < f.mean_v(f.chain2);
  if (!outer) return first_is_upper;
  const auto& op = outer->points;
  const int m = int(op.size());
  int left = 0, right = 0;
  for (int k = 0; k < m; ++k) {
    const double pu = (s.points().row(op[k]) - f.o).dot(f.u);
    if (pu < (s.points().row(op[left]) - f.o).dot(f.u)) left = k;
    if (pu > (s.points().row(op[right]) - f.o).dot(f.u)) right = k;
  }
  // The mean v of the outer chain from its left corner onwards against the other chain's: against
  // v = 0 (the inner corners' line) a smiling child's rolled face, whose outer upper lip dips
  // below that line, read the lips the wrong way round and left its crossed inner lips crossed.
  const auto mean_v = [&](int from, int to) {
    double sum = 0;
    int count = 0;
    for (int k = (from + 1) % m; k != to; k = (k + 1) % m, ++count)
      sum += (s.points().row(op[k]) - f.o).dot(f.v);
    return count > 0 ? sum / count : 0.0;
  };
  const bool chains = left != right && (left + 1) % m != right && (right + 1) % m != left;
  if (chains) {
    const bool forward_is_upper = mean_v(left, right) < mean_v(right, left);
    // chain1 runs forward from corner a; it starts at the left corner when a's u is smaller.
    const bool a_is_left = f.uv(f.a).x() < f.uv(f.b).x();
    first_is_upper = (a_is_left == forward_is_upper);
  }
  return first_is_upper;
}

}  // namespace mien::fap::detail
