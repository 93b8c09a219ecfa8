#include "mien/stylize/portrait_metrics.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mien/core/error.hpp"
#include "mien/stylize/long_edges.hpp"

namespace mien::stylize {
namespace {

constexpr double kHaloLevels = 4.0;   // grey levels beyond the local input range that count
constexpr int kHaloWindow = 9;        // px: the neighbourhood whose range the output must keep
constexpr double kTextureBlur = 2.0;  // px: what finer than this is "fine texture"

cv::Mat luma_of(const cv::Mat& image) {  // CV_32F, 0..255
  cv::Mat grey, f;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = image;
  }
  grey.convertTo(f, CV_32F);
  return f;
}

// The value below which a fraction q of the masked values lie.
float quantile(const cv::Mat& values, const cv::Mat& mask, double q) {
  std::vector<float> v;
  for (int y = 0; y < values.rows; ++y)
    for (int x = 0; x < values.cols; ++x)
      if (mask.at<uchar>(y, x)) v.push_back(values.at<float>(y, x));
  const size_t k = std::min(v.size() - 1, size_t(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

cv::Mat gradient_magnitude(const cv::Mat& f) {
  cv::Mat gx, gy, m;
  cv::Sobel(f, gx, CV_32F, 1, 0, 3, 1.0 / 8, 0, cv::BORDER_REPLICATE);
  cv::Sobel(f, gy, CV_32F, 0, 1, 3, 1.0 / 8, 0, cv::BORDER_REPLICATE);
  cv::magnitude(gx, gy, m);
  return m;
}

}  // namespace

PortraitMetrics measure_portrait(const cv::Mat& input, const cv::Mat& output,
                                 const cv::Mat& mask_in) {
  if (input.empty() || input.size() != output.size() || input.type() != output.type() ||
      input.depth() != CV_8U)
    throw InvalidArgument("measure_portrait: input and output must be 8-bit images of one size");
  cv::Mat mask = mask_in.empty() ? cv::Mat(input.size(), CV_8U, cv::Scalar(255)) : mask_in;
  if (mask.size() != input.size() || mask.type() != CV_8U || cv::countNonZero(mask) == 0)
    throw InvalidArgument(
        "measure_portrait: the mask must be 8-bit, of the image's size, not empty");
  const cv::Mat in = luma_of(input), out = luma_of(output);
  PortraitMetrics m;
  m.tone_shift = std::abs(cv::mean(out, mask)[0] - cv::mean(in, mask)[0]);

  LongEdgeOptions absolute;  // the measure stays what it was, whatever the filter's default
  absolute.relative = false;
  const LongEdges edges = detect_long_edges(in / 255.0, absolute);
  const cv::Mat flat = mask & (edges.strength <= quantile(edges.strength, mask, 0.5));
  const cv::Mat strong = mask & (edges.strength >= quantile(edges.strength, mask, 0.9));

  cv::Mat in_blur, out_blur;
  cv::GaussianBlur(in, in_blur, cv::Size(), kTextureBlur);
  cv::GaussianBlur(out, out_blur, cv::Size(), kTextureBlur);
  const cv::Mat in_fine = in - in_blur, out_fine = out - out_blur;
  const double in_energy = cv::mean(in_fine.mul(in_fine), flat)[0];
  m.flat_texture = in_energy > 0 ? cv::mean(out_fine.mul(out_fine), flat)[0] / in_energy : 0;

  const double in_edge = cv::mean(gradient_magnitude(in), strong)[0];
  m.edge_contrast = in_edge > 0 ? cv::mean(gradient_magnitude(out), strong)[0] / in_edge : 0;

  const cv::Mat window = cv::getStructuringElement(cv::MORPH_RECT, {kHaloWindow, kHaloWindow});
  cv::Mat local_max, local_min;
  cv::dilate(in, local_max, window);
  cv::erode(in, local_min, window);
  const cv::Mat above = out - local_max, below = local_min - out;
  cv::Mat excess;
  cv::max(above, below, excess);  // > 0 outside the local range
  excess.setTo(0, mask == 0);
  double most = 0;
  cv::minMaxLoc(excess, nullptr, &most);
  m.halo_max = std::max(0.0, most);
  m.halo_fraction = double(cv::countNonZero(excess > kHaloLevels)) / cv::countNonZero(mask);
  return m;
}

cv::Mat face_hull_mask(const cv::Size& size, const std::vector<cv::Point2f>& landmarks) {
  if (landmarks.size() < 3) throw InvalidArgument("face_hull_mask: give at least three landmarks");
  std::vector<cv::Point> points, hull;
  for (const auto& p : landmarks) points.emplace_back(cvRound(p.x), cvRound(p.y));
  cv::convexHull(points, hull);
  cv::Mat mask(size, CV_8U, cv::Scalar(0));
  cv::fillConvexPoly(mask, hull, 255);
  return mask;
}

}  // namespace mien::stylize
