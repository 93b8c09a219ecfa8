#include "mien/fap/warp.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"

namespace mien::fap {
namespace {

constexpr double kUnmoved = 1e-6;

bool moved(const std::array<int, 3>& tri, const std::vector<cv::Point2d>& from,
           const std::vector<cv::Point2d>& to) {
  for (int v : tri)
    if (std::abs(from[v].x - to[v].x) > kUnmoved || std::abs(from[v].y - to[v].y) > kUnmoved)
      return true;
  return false;
}

}  // namespace

std::vector<cv::Matx23d> triangle_affines(const Mesh& mesh, const std::vector<cv::Point2d>& from,
                                          const std::vector<cv::Point2d>& to) {
  std::vector<cv::Matx23d> out;
  out.reserve(mesh.triangles.size());
  for (const auto& tri : mesh.triangles) {
    // Solve [from] = A [to; 1] on the three vertices.
    cv::Matx33d t;
    cv::Matx23d f;
    for (int j = 0; j < 3; ++j) {
      t(0, j) = to[tri[j]].x;
      t(1, j) = to[tri[j]].y;
      t(2, j) = 1.0;
      f(0, j) = from[tri[j]].x;
      f(1, j) = from[tri[j]].y;
    }
    bool ok = false;
    const cv::Matx33d inv = t.inv(cv::DECOMP_LU, &ok);
    out.push_back(ok ? cv::Matx23d(f * inv) : cv::Matx23d(1, 0, 0, 0, 1, 0));
  }
  return out;
}

namespace {

// Sets `owner` to `t` on every pixel of `owner` (whose top-left pixel is at `origin`) whose centre
// lies in the triangle, its edges included within 1e-6 px. Two triangles that share an edge both
// cover the pixels on it, so a mesh leaves no pixel between its triangles uncovered (OpenCV's
// polygon filling is not watertight: it left dotted seams along shared edges).
void rasterise_triangle(const cv::Point2d (&p)[3], int t, cv::Point origin, cv::Mat& owner) {
  const double area2 =
      (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x);
  if (!(std::abs(area2) > 1e-12)) return;
  const double sign = area2 > 0 ? 1.0 : -1.0;
  const double y0 = std::min({p[0].y, p[1].y, p[2].y}), y1 = std::max({p[0].y, p[1].y, p[2].y});
  const double x0 = std::min({p[0].x, p[1].x, p[2].x}), x1 = std::max({p[0].x, p[1].x, p[2].x});
  constexpr double kEdge = 1e-6;
  const int row0 = std::max(0, int(std::ceil(y0 - kEdge)) - origin.y);
  const int row1 = std::min(owner.rows - 1, int(std::floor(y1 + kEdge)) - origin.y);
  for (int r = row0; r <= row1; ++r) {
    const double y = r + origin.y;
    double lo = x0 - kEdge, hi = x1 + kEdge;
    for (int e = 0; e < 3; ++e) {
      // Inside: sign * cross(b - a, q - a) >= 0, i.e. a * x + c >= 0 along the row.
      const cv::Point2d& a = p[e];
      const cv::Point2d& b = p[(e + 1) % 3];
      const double ax = -sign * (b.y - a.y);
      const double c = sign * ((b.x - a.x) * (y - a.y) + (b.y - a.y) * a.x);
      const double length = std::hypot(b.x - a.x, b.y - a.y);
      if (ax > 0) {
        lo = std::max(lo, (-c - kEdge * length) / ax);
      } else if (ax < 0) {
        hi = std::min(hi, (-c - kEdge * length) / ax);
      } else if (c < -kEdge * length) {
        lo = hi + 1;  // a horizontal edge with the row outside it
      }
    }
    const int c0 = std::max(0, int(std::ceil(lo)) - origin.x);
    const int c1 = std::min(owner.cols - 1, int(std::floor(hi)) - origin.x);
    int* o = owner.ptr<int>(r);
    for (int c = c0; c <= c1; ++c) o[c] = t;
  }
}

// For every pixel of `box` (destination coordinates): the source position through the affine map
// of the triangle of `active` covering it, or -1 in `owner` where none does. Where two triangles
// share an edge the later one owns it, so every pixel is mapped through exactly one triangle.
void triangle_maps(const std::vector<std::array<int, 3>>& triangles, const std::vector<int>& active,
                   const std::vector<cv::Matx23d>& affines, const std::vector<cv::Point2d>& to,
                   cv::Rect box, cv::Mat& owner, cv::Mat& map_x, cv::Mat& map_y) {
  owner = cv::Mat(box.size(), CV_32S, cv::Scalar(-1));
  for (int t : active) {
    const cv::Point2d p[3] = {to[triangles[t][0]], to[triangles[t][1]], to[triangles[t][2]]};
    rasterise_triangle(p, t, box.tl(), owner);
  }
  map_x.create(box.size(), CV_32F);
  map_y.create(box.size(), CV_32F);
  for (int y = 0; y < box.height; ++y) {
    const int* o = owner.ptr<int>(y);
    float* mx = map_x.ptr<float>(y);
    float* my = map_y.ptr<float>(y);
    const double py = y + box.y;
    for (int x = 0; x < box.width; ++x) {
      const double px = x + box.x;
      if (o[x] < 0) {
        mx[x] = float(px);
        my[x] = float(py);
        continue;
      }
      const cv::Matx23d& a = affines[o[x]];
      mx[x] = float(a(0, 0) * px + a(0, 1) * py + a(0, 2));
      my[x] = float(a(1, 0) * px + a(1, 1) * py + a(1, 2));
    }
  }
}

cv::Rect triangle_box(const std::array<int, 3>& tri, const std::vector<cv::Point2d>& to) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (int v : tri) {
    x0 = std::min(x0, to[v].x), x1 = std::max(x1, to[v].x);
    y0 = std::min(y0, to[v].y), y1 = std::max(y1, to[v].y);
  }
  // Clamped so that landmarks far off the photo cannot overflow the integer box.
  auto c = [](double v) { return int(std::clamp(v, -1e8, 1e8)); };
  return cv::Rect(cv::Point(c(std::floor(x0)), c(std::floor(y0))),
                  cv::Point(c(std::ceil(x1)) + 1, c(std::ceil(y1)) + 1));
}

}  // namespace

WarpResult warp_piecewise_affine(const cv::Mat& image, const Mesh& mesh,
                                 const std::vector<cv::Point2d>& to) {
  if (image.empty() || image.depth() != CV_8U)
    throw InvalidArgument("warp_piecewise_affine: the image must be 8-bit and not empty");
  if (to.size() != mesh.vertices.size()) {
    throw InvalidArgument("warp_piecewise_affine: " + std::to_string(to.size()) +
                          " vertices for a mesh of " + std::to_string(mesh.vertices.size()));
  }
  WarpResult r;
  r.image = image.clone();
  r.folded = folded_triangles(mesh, to);
  const auto& from = mesh.vertices;
  std::vector<int> active;
  cv::Rect box;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!moved(mesh.triangles[t], from, to)) continue;
    active.push_back(int(t));
    const cv::Rect tb = triangle_box(mesh.triangles[t], to);
    box = box.area() == 0 ? tb : (box | tb);
  }
  box &= cv::Rect(0, 0, image.cols, image.rows);
  r.moved_triangles = int(active.size());
  r.region = box;
  if (active.empty() || box.area() == 0) return r;
  cv::Mat owner, map_x, map_y;
  triangle_maps(mesh.triangles, active, triangle_affines(mesh, from, to), to, box, owner, map_x,
                map_y);
  cv::Mat out_roi = r.image(box);
  cv::remap(image, out_roi, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  // Pixels no moved triangle covers keep their value bit for bit.
  cv::Mat untouched = owner < 0;
  image(box).copyTo(out_roi, untouched);
  return r;
}

FrameWarp warp_between_frames(const cv::Mat& source,
                              const std::vector<std::array<int, 3>>& triangles,
                              const std::vector<cv::Point2d>& from,
                              const std::vector<cv::Point2d>& to, cv::Rect box) {
  if (source.empty()) throw InvalidArgument("warp_between_frames: empty source image");
  if (from.size() != to.size())
    throw InvalidArgument("warp_between_frames: the two frames have different vertex counts");
  for (const auto& tri : triangles)
    for (int v : tri)
      if (v < 0 || v >= int(to.size()))
        throw InvalidArgument("warp_between_frames: a triangle names a missing vertex");
  FrameWarp r;
  r.box = box;
  r.image = cv::Mat(box.size(), source.type(), cv::Scalar::all(0));
  r.covered = cv::Mat(box.size(), CV_8U, cv::Scalar(0));
  if (box.area() == 0 || triangles.empty()) return r;
  Mesh mesh;
  mesh.triangles = triangles;
  const auto affines = triangle_affines(mesh, from, to);
  std::vector<int> active;
  for (size_t t = 0; t < triangles.size(); ++t)
    if ((triangle_box(triangles[t], to) & box).area() > 0) active.push_back(int(t));
  cv::Mat owner, map_x, map_y;
  triangle_maps(triangles, active, affines, to, box, owner, map_x, map_y);
  cv::remap(source, r.image, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  r.covered = owner >= 0;
  r.image.setTo(cv::Scalar::all(0), owner < 0);
  return r;
}

}  // namespace mien::fap
