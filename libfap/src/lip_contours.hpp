// A scheme's contours (lips, eyes) by name and as polygons, and their corners: shared by the mouth
// shading, the contours that meet, the textures and the warp evaluation. Private to libfap.
#pragma once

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

}  // namespace mien::fap::detail
