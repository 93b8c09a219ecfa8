#include "draw.hpp"

#include <opencv2/imgproc.hpp>

namespace mien::cli {

cv::Mat draw_landmarks(const cv::Mat& image, const shape::Shape& s, const shape::Scheme& scheme,
                       const cv::Scalar& colour) {
  cv::Mat out;
  if (image.channels() == 1) {
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  } else {
    out = image.clone();
  }
  const int thick = std::max(1, int(std::lround(std::max(out.cols, out.rows) / 500.0)));
  auto px = [&](int i) {
    return cv::Point(int(std::lround(s.x(i) * 16)), int(std::lround(s.y(i) * 16)));
  };
  for (const auto& c : scheme.contours) {
    for (size_t j = 0; j + 1 < c.points.size() + (c.closed ? 1 : 0); ++j) {
      const int a = c.points[j], b = c.points[(j + 1) % c.points.size()];
      if (a < s.size() && b < s.size()) cv::line(out, px(a), px(b), colour, thick, cv::LINE_AA, 4);
    }
  }
  for (int i = 0; i < s.size(); ++i) {
    cv::circle(out, px(i), (thick + 1) * 16, {0, 0, 255}, cv::FILLED, cv::LINE_AA, 4);
  }
  return out;
}

}  // namespace mien::cli
