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

using detail::contour_named;
using detail::polygon;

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
  // v at `at` along a chain, the corners closing it at v = 0.
  double v_of(const std::vector<int>& c, double at) const {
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
  }
};

// The frame with corners a and b (positions in `idx`).
ContourFrame contour_frame(const shape::Shape& s, const std::vector<int>& idx, int a, int b) {
  ContourFrame f;
  f.s = &s;
  f.idx = &idx;
  const int n = int(idx.size());
  f.a = a, f.b = b;
  f.o = s.points().row(idx[f.a]);
  f.u = (s.points().row(idx[f.b]) - f.o).normalized();
  f.v = Eigen::RowVector2d(-f.u.y(), f.u.x());
  for (int k = (f.a + 1) % n; k != f.b; k = (k + 1) % n) f.chain1.push_back(k);
  for (int k = (f.b + 1) % n; k != f.a; k = (k + 1) % n) f.chain2.push_back(k);
  return f;
}

// The frame whose corners are the contour's two points farthest apart in `s`.
ContourFrame contour_frame(const shape::Shape& s, const std::vector<int>& idx) {
  const auto [a, b] = detail::farthest_pair(s, idx);
  return contour_frame(s, idx, a, b);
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
bool first_chain_is_upper(const ContourFrame& f, const shape::Shape& s,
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
  double forward_v = 0;  // mean v of the outer chain from its left corner onwards
  int count = 0;
  for (int k = (left + 1) % m; k != right; k = (k + 1) % m)
    forward_v += (s.points().row(op[k]) - f.o).dot(f.v), ++count;
  if (count > 0 && left != right) {
    const bool forward_is_upper = forward_v / count < 0;
    // chain1 runs forward from corner a; it starts at the left corner when a's u is smaller.
    const bool a_is_left = f.uv(f.a).x() < f.uv(f.b).x();
    first_is_upper = (a_is_left == forward_is_upper);
  }
  return first_is_upper;
}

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
