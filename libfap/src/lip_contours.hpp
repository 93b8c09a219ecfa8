// The lip contours of a scheme as polygons: shared by the mouth shading and the lip uncrossing.
// Private to libfap.
#pragma once

#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::fap::detail {

inline const shape::Contour* contour_named(const shape::Scheme& s, const std::string& name) {
  for (const auto& c : s.contours)
    if (c.name == name) return &c;
  return nullptr;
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
