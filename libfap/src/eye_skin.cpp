#include "mien/fap/eye_skin.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "lip_contours.hpp"
#include "mien/fap/eyelids.hpp"

namespace mien::fap {
namespace {

using detail::ContourFrame;
using shape::Shape;

struct EyeAndBrow {
  const shape::Contour* eye = nullptr;
  const shape::Contour* brow = nullptr;
};

std::vector<EyeAndBrow> eyes_and_brows(const shape::Scheme& scheme) {
  std::vector<EyeAndBrow> out;
  for (const char* side : {"right", "left"}) {
    const shape::Contour* eye = detail::contour_named(scheme, std::string(side) + "_eye");
    const shape::Contour* brow = detail::contour_named(scheme, std::string(side) + "_brow");
    if (eye && brow && eye->points.size() >= 4 && brow->points.size() >= 2)
      out.push_back({eye, brow});
  }
  return out;
}

// A displacement known at increasing knots u_k, at `at`: per component the monotone cubic
// Hermite curve (Fritsch and Carlson 1980), constant beyond the ends. Through the knots with no
// corner at them, which a piecewise-linear warp has along a lid, and never beyond its neighbours'
// values (no bulge of a lid past its own landmarks, where it could fold against the other lid).
Eigen::Vector2d smooth_at(const std::vector<double>& u, const std::vector<Eigen::Vector2d>& d,
                          double at) {
  const size_t n = u.size();
  if (at <= u.front()) return d.front();
  if (at >= u.back()) return d.back();
  size_t k = 0;
  while (k + 2 < n && at > u[k + 1]) ++k;
  const double h = u[k + 1] - u[k];
  if (h <= 1e-12) return d[k];
  auto secant = [&](size_t i, int c) {  // of segment i (knots i, i + 1)
    const double span = u[i + 1] - u[i];
    return span > 1e-12 ? (d[i + 1][c] - d[i][c]) / span : 0.0;
  };
  auto tangent = [&](size_t i, int c) {
    if (i == 0) return secant(0, c);
    if (i == n - 1) return secant(n - 2, c);
    const double a = secant(i - 1, c), b = secant(i, c);
    if (a * b <= 0) return 0.0;  // a turning knot stays flat: no overshoot
    const double m = 0.5 * (a + b), limit = 3 * std::min(std::abs(a), std::abs(b));
    return std::clamp(m, -limit, limit);
  };
  const double t = (at - u[k]) / h, t2 = t * t, t3 = t2 * t;
  Eigen::Vector2d out;
  for (int c = 0; c < 2; ++c)
    out[c] = (2 * t3 - 3 * t2 + 1) * d[k][c] + (t3 - 2 * t2 + t) * h * tangent(k, c) +
             (-2 * t3 + 3 * t2) * d[k + 1][c] + (t3 - t2) * h * tangent(k + 1, c);
  return out;
}

// The moved upper-lid midpoints kept kLidGap above the moved lower lid (its landmarks and
// midpoints, linear between them), across the neutral eye's corner line `f`: near a corner the
// opening is narrow, and a midpoint moved as far as the lid's middle would cross it.
template <class LidPoint>
void keep_above_lower_lid(const ContourFrame& f, const Shape& moved, const std::vector<int>& lower,
                          const std::vector<LidPoint>& lower_mids,
                          std::vector<LidPoint>& upper_mids) {
  const Eigen::Vector2d o = f.o.transpose(), u = f.u.transpose(), v = f.v.transpose();
  std::vector<Eigen::Vector2d> profile;  // (along, across) of the moved lower lid
  for (int i : lower) {
    const Eigen::Vector2d q(moved.x(i), moved.y(i));
    profile.emplace_back((q - o).dot(u), (q - o).dot(v));
  }
  for (const LidPoint& l : lower_mids) {
    const Eigen::Vector2d q = l.p + l.d;
    profile.emplace_back((q - o).dot(u), (q - o).dot(v));
  }
  std::sort(profile.begin(), profile.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x(); });
  for (LidPoint& l : upper_mids) {
    const Eigen::Vector2d q = l.p + l.d;
    const double along = (q - o).dot(u), across = (q - o).dot(v);
    const double lower_across = ContourFrame::v_at(profile, along);
    if (across <= lower_across - kLidGap) continue;
    l.d += (lower_across - kLidGap - across) * v;
  }
}

// One eye's extra points on `neutral` (where its lids are apart), and with `moved` where they go:
// the midpoints of the upper and the lower lid's segments, corner to corner, moved along the lid
// by smooth_at through its landmarks' moves, and halfway from each upper-lid point and midpoint
// (corners excepted) up to the brow, moved by the mean of that lid point's and the brow's move
// there (as a warp between the lid and the brow moves it, linearly up the skin). False where the
// lids cannot be told apart.
bool eye_points(const Shape& neutral, const Shape* moved, const EyeAndBrow& e,
                std::vector<cv::Point2d>& out) {
  const ContourFrame f = detail::contour_frame(neutral, e.eye->points);
  if (f.chain1.empty() || f.chain2.empty()) return false;
  const bool first_is_upper = f.mean_v(f.chain1) < f.mean_v(f.chain2);
  const std::vector<int>& idx = e.eye->points;
  // Each lid from corner a to corner b, as landmark indices (chain1 runs forward from a to b,
  // chain2 from b to a).
  auto lid = [&](const std::vector<int>& chain, bool forward) {
    std::vector<int> l = {idx[f.a]};
    if (forward) {
      for (int k : chain) l.push_back(idx[k]);
    } else {
      for (auto it = chain.rbegin(); it != chain.rend(); ++it) l.push_back(idx[*it]);
    }
    l.push_back(idx[f.b]);
    return l;
  };
  const std::vector<int> upper = first_is_upper ? lid(f.chain1, true) : lid(f.chain2, false);
  const std::vector<int> lower = first_is_upper ? lid(f.chain2, false) : lid(f.chain1, true);
  auto at = [&](int i) { return Eigen::Vector2d(neutral.x(i), neutral.y(i)); };
  auto move = [&](int i) {
    return Eigen::Vector2d(moved->x(i) - neutral.x(i), moved->y(i) - neutral.y(i));
  };
  auto along = [&](const Eigen::Vector2d& p) { return (p - f.o.transpose()).dot(f.u.transpose()); };
  auto knots = [&](const std::vector<int>& l, std::vector<double>& u,
                   std::vector<Eigen::Vector2d>& d) {
    for (int i : l) {
      u.push_back(along(at(i)));
      d.push_back(moved ? move(i) : Eigen::Vector2d(0, 0));
    }
  };
  std::vector<double> uu, ul;
  std::vector<Eigen::Vector2d> du, dl;
  knots(upper, uu, du);
  knots(lower, ul, dl);
  struct LidPoint {
    Eigen::Vector2d p, d;
  };
  std::vector<LidPoint> upper_mids, lower_mids;
  std::vector<LidPoint> upper_inner;  // upper-lid points and midpoints, corners excepted
  for (size_t k = 0; k + 1 < upper.size(); ++k) {
    const Eigen::Vector2d mid = 0.5 * (at(upper[k]) + at(upper[k + 1]));
    upper_mids.push_back({mid, smooth_at(uu, du, along(mid))});
    upper_inner.push_back(upper_mids.back());
    if (k + 2 < upper.size()) upper_inner.push_back({at(upper[k + 1]), du[k + 1]});
  }
  for (size_t k = 0; k + 1 < lower.size(); ++k) {
    const Eigen::Vector2d mid = 0.5 * (at(lower[k]) + at(lower[k + 1]));
    lower_mids.push_back({mid, smooth_at(ul, dl, along(mid))});
  }
  if (moved) keep_above_lower_lid(f, *moved, lower, lower_mids, upper_mids);
  for (const LidPoint& l : upper_mids) out.emplace_back(l.p.x() + l.d.x(), l.p.y() + l.d.y());
  for (const LidPoint& l : lower_mids) out.emplace_back(l.p.x() + l.d.x(), l.p.y() + l.d.y());
  // The brow's points sorted by x: its line (x, y) on the neutral, linear between them and
  // constant beyond its ends, and its moves, which bend smoothly along x as the lids' along the
  // eye.
  std::vector<int> brow = e.brow->points;
  std::sort(brow.begin(), brow.end(), [&](int a, int b) { return neutral.x(a) < neutral.x(b); });
  std::vector<Eigen::Vector2d> brow_line, bd;
  std::vector<double> bx;
  for (int i : brow) {
    brow_line.push_back(at(i));
    bx.push_back(neutral.x(i));
    bd.push_back(moved ? move(i) : Eigen::Vector2d(0, 0));
  }
  for (const LidPoint& l : upper_inner) {
    const double brow_y = ContourFrame::v_at(brow_line, l.p.x());
    const Eigen::Vector2d skin(l.p.x(), l.p.y() + 0.5 * (brow_y - l.p.y()));
    const Eigen::Vector2d d = 0.5 * (l.d + smooth_at(bx, bd, l.p.x()));
    out.emplace_back(skin.x() + d.x(), skin.y() + d.y());
  }
  for (size_t k = 0; k + 1 < brow.size(); ++k) {
    const Eigen::Vector2d mid = 0.5 * (at(brow[k]) + at(brow[k + 1]));
    const Eigen::Vector2d d = smooth_at(bx, bd, mid.x());
    out.emplace_back(mid.x() + d.x(), mid.y() + d.y());
  }
  return true;
}

}  // namespace

std::vector<cv::Point2d> eye_skin_points(const shape::Scheme& scheme, const Shape& neutral) {
  std::vector<cv::Point2d> out;
  for (const EyeAndBrow& e : eyes_and_brows(scheme)) eye_points(neutral, nullptr, e, out);
  return out;
}

std::vector<cv::Point2d> move_eye_skin(const shape::Scheme& scheme, const Shape& neutral,
                                       const Shape& moved) {
  std::vector<cv::Point2d> out;
  for (const EyeAndBrow& e : eyes_and_brows(scheme)) eye_points(neutral, &moved, e, out);
  return out;
}

Shape with_points(const Shape& s, const std::vector<cv::Point2d>& extra) {
  Shape out(s.size() + int(extra.size()));
  for (int i = 0; i < s.size(); ++i) out.set(i, s.x(i), s.y(i));
  for (size_t k = 0; k < extra.size(); ++k) out.set(s.size() + int(k), extra[k].x, extra[k].y);
  return out;
}

}  // namespace mien::fap
