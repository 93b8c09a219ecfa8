#include "mien/fap/mouth.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mien::fap {
namespace {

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

std::vector<cv::Point> fixed_point(const std::vector<cv::Point2f>& p, cv::Point2f offset) {
  std::vector<cv::Point> out;
  for (const auto& q : p)
    out.emplace_back(int(std::lround((q.x - offset.x) * 16)),
                     int(std::lround((q.y - offset.y) * 16)));
  return out;
}

}  // namespace

MouthFill fill_open_mouth(cv::Mat& image, const shape::Scheme& scheme, const shape::Shape& neutral,
                          const shape::Shape& expressed, double min_growth) {
  MouthFill r;
  const shape::Contour* inner = contour_named(scheme, "inner_lips");
  const shape::Contour* outer = contour_named(scheme, "outer_lips");
  if (!inner || image.empty()) return r;
  const auto open_poly = polygon(expressed, *inner);
  r.neutral_area = std::abs(cv::contourArea(polygon(neutral, *inner)));
  r.expression_area = std::abs(cv::contourArea(open_poly));
  if (r.expression_area < 4.0 || r.expression_area < r.neutral_area * (1.0 + min_growth)) return r;
  r.strength = std::clamp(1.0 - r.neutral_area / r.expression_area, 0.0, 1.0);

  // Work in a padded box around the outer lips.
  const auto lips = outer ? polygon(expressed, *outer) : open_poly;
  cv::Rect box = cv::boundingRect(lips);
  const int pad = std::max(4, box.width / 8);
  box = cv::Rect(box.x - pad, box.y - pad, box.width + 2 * pad, box.height + 2 * pad) &
        cv::Rect(0, 0, image.cols, image.rows);
  if (box.area() == 0) return r;
  const cv::Point2f offset(float(box.x), float(box.y));
  cv::Mat mask(box.size(), CV_8U, cv::Scalar(0));
  cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{fixed_point(open_poly, offset)},
               cv::Scalar(255), cv::LINE_AA, 4);

  // The cavity tone: the mean lip colour darkened to a fifth.
  cv::Scalar lip = cv::mean(image(box), mask);
  if (outer) {
    cv::Mat lip_mask(box.size(), CV_8U, cv::Scalar(0));
    cv::fillPoly(lip_mask, std::vector<std::vector<cv::Point>>{fixed_point(lips, offset)},
                 cv::Scalar(255), cv::LINE_8, 4);
    lip_mask.setTo(0, mask);
    if (cv::countNonZero(lip_mask) > 0) lip = cv::mean(image(box), lip_mask);
  }
  // Shading: darkest at the opening's centre line, lighter towards the lips (distance transform).
  cv::Mat inside;
  cv::threshold(mask, inside, 127, 255, cv::THRESH_BINARY);
  cv::Mat dist;
  cv::distanceTransform(inside, dist, cv::DIST_L2, 3);
  double max_dist = 0;
  cv::minMaxLoc(dist, nullptr, &max_dist);
  cv::Mat alpha;
  mask.convertTo(alpha, CV_32F, 1.0 / 255);
  const double sigma = std::max(0.8, 0.15 * max_dist);
  cv::GaussianBlur(alpha, alpha, cv::Size(), sigma);
  alpha = cv::min(alpha * 1.4, 1.0);  // the blur halves the edge; keep the inside opaque
  alpha *= r.strength;
  const int channels = image.channels();
  for (int y = 0; y < box.height; ++y) {
    uchar* px = image.ptr<uchar>(y + box.y) + box.x * channels;
    const float* a = alpha.ptr<float>(y);
    const float* d = dist.ptr<float>(y);
    for (int x = 0; x < box.width; ++x) {
      if (a[x] <= 0.f) continue;
      const double depth = max_dist > 0 ? std::min(1.0, d[x] / max_dist) : 1.0;
      const double tone = 0.28 - 0.16 * depth;  // fraction of the lip colour
      for (int c = 0; c < channels; ++c) {
        const double cavity = lip[c] * tone;
        px[x * channels + c] =
            cv::saturate_cast<uchar>((1 - a[x]) * px[x * channels + c] + a[x] * cavity);
      }
    }
  }
  r.applied = true;
  return r;
}

}  // namespace mien::fap
