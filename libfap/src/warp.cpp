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
  const cv::Rect frame(0, 0, image.cols, image.rows);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!moved(mesh.triangles[t], from, to)) continue;
    active.push_back(int(t));
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (int v : mesh.triangles[t]) {
      x0 = std::min(x0, to[v].x), x1 = std::max(x1, to[v].x);
      y0 = std::min(y0, to[v].y), y1 = std::max(y1, to[v].y);
    }
    const cv::Rect tb(cv::Point(int(std::floor(x0)), int(std::floor(y0))),
                      cv::Point(int(std::ceil(x1)) + 1, int(std::ceil(y1)) + 1));
    box = box.area() == 0 ? tb : (box | tb);
  }
  box &= frame;
  r.moved_triangles = int(active.size());
  r.region = box;
  if (active.empty() || box.area() == 0) return r;

  // Which moved triangle covers each pixel of the region (-1: none, the pixel stays).
  cv::Mat owner(box.size(), CV_32S, cv::Scalar(-1));
  for (int t : active) {
    cv::Point poly[3];
    for (int j = 0; j < 3; ++j) {
      const cv::Point2d& p = to[mesh.triangles[t][j]];
      // fillConvexPoly with 8 fractional bits rasterises the exact triangle.
      poly[j] =
          cv::Point(int(std::lround((p.x - box.x) * 256)), int(std::lround((p.y - box.y) * 256)));
    }
    cv::fillConvexPoly(owner, poly, 3, cv::Scalar(t), cv::LINE_8, 8);
  }
  const auto affines = triangle_affines(mesh, from, to);
  cv::Mat map_x(box.size(), CV_32F), map_y(box.size(), CV_32F);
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
  cv::Mat out_roi = r.image(box);
  cv::remap(image, out_roi, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  // Pixels no moved triangle covers keep their value bit for bit.
  cv::Mat untouched = owner < 0;
  image(box).copyTo(out_roi, untouched);
  return r;
}

}  // namespace mien::fap
