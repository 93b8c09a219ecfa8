// Inner lips that cross are moved to meet (mouth.hpp).
#include <algorithm>

#include "lip_contours.hpp"
#include "mien/fap/mouth.hpp"

namespace mien::fap {
namespace {

using detail::contour_named;

// The mouth frame of the inner-lip contour: o at corner a, u along the corners a -> b (the
// contour's two points farthest apart), v across; and the two chains between the corners.
struct MouthFrame {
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

MouthFrame mouth_frame(const shape::Shape& s, const std::vector<int>& idx) {
  MouthFrame f;
  f.s = &s;
  f.idx = &idx;
  const int n = int(idx.size());
  double best = -1;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double d = (s.points().row(idx[i]) - s.points().row(idx[j])).squaredNorm();
      if (d > best) best = d, f.a = i, f.b = j;
    }
  f.o = s.points().row(idx[f.a]);
  f.u = (s.points().row(idx[f.b]) - f.o).normalized();
  f.v = Eigen::RowVector2d(-f.u.y(), f.u.x());
  for (int k = (f.a + 1) % n; k != f.b; k = (k + 1) % n) f.chain1.push_back(k);
  for (int k = (f.b + 1) % n; k != f.a; k = (k + 1) % n) f.chain2.push_back(k);
  return f;
}

// Which chain is the upper lip cannot be read from the inner points themselves (crossed, they
// may lie the wrong way round). The outer lips, whose halves are well apart, tell which way
// round the contours run: the scheme lists both in the same rotational direction. Without them,
// the chain on the negative-v side (v points down the face for a level mouth).
bool first_chain_is_upper(const MouthFrame& f, const shape::Shape& s, const shape::Contour* outer) {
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

}  // namespace

shape::Shape uncross_inner_lips(const shape::Scheme& scheme, const shape::Shape& s) {
  const shape::Contour* inner = contour_named(scheme, "inner_lips");
  if (!inner || inner->points.size() < 4) return s;
  const MouthFrame f = mouth_frame(s, inner->points);
  if (f.chain1.empty() || f.chain2.empty()) return s;
  const bool first_is_upper = first_chain_is_upper(f, s, contour_named(scheme, "outer_lips"));
  const std::vector<int>& upper = first_is_upper ? f.chain1 : f.chain2;
  const std::vector<int>& lower = first_is_upper ? f.chain2 : f.chain1;
  shape::Shape out = s;
  auto move = [&](int k, double new_v) {
    const Eigen::Vector2d p = f.uv(k);
    const Eigen::RowVector2d q = f.o + p.x() * f.u + new_v * f.v;
    out.set(inner->points[k], q.x(), q.y());
  };
  for (int k : upper) {
    const Eigen::Vector2d p = f.uv(k);
    const double other = f.v_of(lower, p.x());
    if (p.y() > other) move(k, 0.5 * (p.y() + other));
  }
  for (int k : lower) {
    const Eigen::Vector2d p = f.uv(k);
    const double other = f.v_of(upper, p.x());
    if (p.y() < other) move(k, 0.5 * (p.y() + other));
  }
  return out;
}

}  // namespace mien::fap
