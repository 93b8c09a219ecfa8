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

// Within kLipColourDistance (Euclidean, 8-bit units) of the lip tone at `q`.
constexpr double kLipColourDistance = 45.0;
// The opening is shaded when at least this fraction of its stretched texture is lip-coloured.
constexpr double kLipFraction = 0.5;
bool looks_like(const cv::Mat& image, cv::Point2f q, const cv::Scalar& tone) {
  const int x = std::clamp(int(std::lround(q.x)), 0, image.cols - 1);
  const int y = std::clamp(int(std::lround(q.y)), 0, image.rows - 1);
  const uchar* px = image.ptr<uchar>(y) + x * image.channels();
  double d2 = 0;
  for (int c = 0; c < image.channels(); ++c) d2 += (px[c] - tone[c]) * (px[c] - tone[c]);
  return d2 <= kLipColourDistance * kLipColourDistance;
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
  // The lip tone: the median colour of the neutral lip band (between the contours), robust to
  // teeth that an imprecise inner-lip fit leaves inside the band.
  cv::Scalar lip_tone;
  if (outer) {
    cv::Mat band(box.size(), CV_8U, cv::Scalar(0)), inside(box.size(), CV_8U, cv::Scalar(0));
    cv::fillPoly(band, fixed(polygon(neutral, *outer), offset), cv::Scalar(255), cv::LINE_8, 4);
    cv::fillPoly(inside, fixed(neutral_poly, offset), cv::Scalar(255), cv::LINE_8, 4);
    band.setTo(0, inside);
    lip_tone = median_colour(photo(box), band);
  }
  cv::Mat stretched(box.size(), CV_8U, cv::Scalar(0));
  int candidates = 0, lip_like = 0;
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
            r.neutral_area >= 1.0 && cv::pointPolygonTest(neutral_poly, q, true) >= 0.5;
        if (!from_opening) {
          s[x] = 255;
          ++candidates;
          if (!outer || looks_like(photo, q, lip_tone)) ++lip_like;
        }
        break;
      }
    }
  }
  // Texture from outside the neutral opening is shaded when it is mostly lip. When it is mostly
  // teeth or a dark mouth that the inner-lip landmarks missed, the warp's texture is the better
  // picture and stays. The decision is for the whole opening: per pixel it leaves holes.
  if (candidates == 0 || lip_like < kLipFraction * candidates) return r;
  r.shaded_pixels = cv::countNonZero(stretched);
  if (r.shaded_pixels == 0) return r;

  // The fill tone: the neutral opening's own colour, or a dark tone of the lips.
  r.cavity = r.neutral_area < kOpenNeutralArea;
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

}  // namespace mien::fap
