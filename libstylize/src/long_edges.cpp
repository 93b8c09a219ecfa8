#include "mien/stylize/long_edges.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"

namespace mien::stylize {
namespace {

constexpr double kBrightnessBlur = 8.0;  // px: the local brightness of relative strength
constexpr double kDarkest = 0.15;        // its floor: noise in black hair is not raised beyond 3.3x

}  // namespace

void LongEdgeOptions::validate() const {
  if (!(blur_sigma >= 0) || !(tensor_sigma > 0))
    throw InvalidArgument("LongEdgeOptions: sigmas must be > 0");
  if (length_passes < 0 || length_passes > 8)
    throw InvalidArgument("LongEdgeOptions: length_passes must be in [0, 8]");
}

LongEdges detect_long_edges(const cv::Mat& luminance, const LongEdgeOptions& o) {
  o.validate();
  if (luminance.empty() || luminance.type() != CV_32F)
    throw InvalidArgument("detect_long_edges: the luminance must be CV_32F, one channel");
  // A fresh buffer: blurring into a header of the input would smooth the caller's image too.
  cv::Mat u;
  if (o.blur_sigma > 0) {
    cv::GaussianBlur(luminance, u, cv::Size(), o.blur_sigma);
  } else {
    u = luminance;
  }
  cv::Mat gx, gy;
  // Sobel / 8: the derivative per pixel.
  cv::Sobel(u, gx, CV_32F, 1, 0, 3, 1.0 / 8, 0, cv::BORDER_REPLICATE);
  cv::Sobel(u, gy, CV_32F, 0, 1, 3, 1.0 / 8, 0, cv::BORDER_REPLICATE);
  LongEdges e;
  cv::magnitude(gx, gy, e.magnitude);
  // Orientation from the smoothed structure tensor: stable where the gradient is noisy.
  cv::Mat jxx = gx.mul(gx), jxy = gx.mul(gy), jyy = gy.mul(gy);
  for (cv::Mat* m : {&jxx, &jxy, &jyy}) cv::GaussianBlur(*m, *m, cv::Size(), o.tensor_sigma);
  cv::Mat two_theta;
  cv::phase(jxx - jyy, 2 * jxy, two_theta);  // [0, 2 pi)
  e.orientation = 0.5 * two_theta;

  // Length: average the magnitude along the tangent (perpendicular to e^o) with doubling steps,
  // 3-tap averages at +-1, +-2, +-4, ... px: about 2^passes px each way.
  const int h = u.rows, w = u.cols;
  cv::Mat tx(u.size(), CV_32F), ty(u.size(), CV_32F);
  for (int y = 0; y < h; ++y) {
    const float* th = e.orientation.ptr<float>(y);
    float* a = tx.ptr<float>(y);
    float* b = ty.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      a[x] = -std::sin(th[x]);
      b[x] = std::cos(th[x]);
    }
  }
  cv::Mat s = e.magnitude.clone();
  cv::Mat fwd_x(u.size(), CV_32F), fwd_y(u.size(), CV_32F), back_x(u.size(), CV_32F),
      back_y(u.size(), CV_32F), ahead, behind;
  for (int pass = 0; pass < o.length_passes; ++pass) {
    const float step = float(1 << pass);
    for (int y = 0; y < h; ++y) {
      const float* a = tx.ptr<float>(y);
      const float* b = ty.ptr<float>(y);
      float *fx = fwd_x.ptr<float>(y), *fy = fwd_y.ptr<float>(y), *bx = back_x.ptr<float>(y),
            *by = back_y.ptr<float>(y);
      for (int x = 0; x < w; ++x) {
        fx[x] = x + step * a[x];
        fy[x] = y + step * b[x];
        bx[x] = x - step * a[x];
        by[x] = y - step * b[x];
      }
    }
    cv::remap(s, ahead, fwd_x, fwd_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::remap(s, behind, back_x, back_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    s = (s + ahead + behind) * (1.0 / 3.0);
  }
  // e': the geometric mean of the pixel's own magnitude and the mean along its edge, so that a
  // pixel on a long edge keeps its strength, a short strong edge (an eye, a nostril) keeps part of
  // it, and short weak texture edges fade.
  cv::sqrt(e.magnitude.mul(s), e.strength);
  if (o.relative) {
    cv::Mat brightness;
    cv::GaussianBlur(u, brightness, cv::Size(), kBrightnessBlur);
    cv::max(brightness, kDarkest, brightness);
    cv::divide(e.strength, brightness, e.strength, 0.5);
  }
  return e;
}

}  // namespace mien::stylize
