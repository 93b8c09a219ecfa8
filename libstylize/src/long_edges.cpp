#include "mien/stylize/long_edges.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"

namespace mien::stylize {
namespace {

constexpr double kBrightnessBlur = 8.0;  // px: the local brightness of relative strength
constexpr double kDarkest = 0.15;        // its floor: noise in black hair is not raised beyond 3.3x
constexpr int kBrightnessScale = 4;      // the brightness is blurred at a quarter of the size

// The bilinear value of `s` at (x, y), the coordinates clamped to the image: the border
// replicated, as cv::remap's BORDER_REPLICATE.
inline float sample(const cv::Mat& s, float x, float y) {
  x = std::min(std::max(x, 0.f), float(s.cols - 1));
  y = std::min(std::max(y, 0.f), float(s.rows - 1));
  const int x0 = std::min(int(x), s.cols - 2 < 0 ? 0 : s.cols - 2);
  const int y0 = std::min(int(y), s.rows - 2 < 0 ? 0 : s.rows - 2);
  const int x1 = std::min(x0 + 1, s.cols - 1), y1 = std::min(y0 + 1, s.rows - 1);
  const float fx = x - float(x0), fy = y - float(y0);
  const float* r0 = s.ptr<float>(y0);
  const float* r1 = s.ptr<float>(y1);
  const float top = r0[x0] + fx * (r0[x1] - r0[x0]);
  const float bottom = r1[x0] + fx * (r1[x1] - r1[x0]);
  return top + fy * (bottom - top);
}

// sample() where (x, y) is known to lie at least a pixel inside the image.
inline float sample_inside(const cv::Mat& s, float x, float y) {
  const int x0 = int(x), y0 = int(y);
  const float fx = x - float(x0), fy = y - float(y0);
  const float* r0 = s.ptr<float>(y0) + x0;
  const float* r1 = s.ptr<float>(y0 + 1) + x0;
  const float top = r0[0] + fx * (r0[1] - r0[0]);
  const float bottom = r1[0] + fx * (r1[1] - r1[0]);
  return top + fy * (bottom - top);
}

// The local brightness: `u` blurred with a Gaussian of kBrightnessBlur px, computed on a copy a
// quarter the size (area-averaged, blurred by a quarter of the sigma, enlarged bilinearly): the
// blur is smooth at that scale, and a 49-tap kernel over every pixel cost a fifth of the filter.
cv::Mat local_brightness(const cv::Mat& u) {
  const int k = kBrightnessScale;
  if (u.cols < 4 * k || u.rows < 4 * k) {
    cv::Mat b;
    cv::GaussianBlur(u, b, cv::Size(), kBrightnessBlur);
    return b;
  }
  cv::Mat small, blurred, b;
  cv::resize(u, small, cv::Size((u.cols + k - 1) / k, (u.rows + k - 1) / k), 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(small, blurred, cv::Size(), kBrightnessBlur / k);
  cv::resize(blurred, b, u.size(), 0, 0, cv::INTER_LINEAR);
  return b;
}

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
  const int h = u.rows, w = u.cols;
  cv::Mat gx, gy;
  // Sobel / 8: the derivative per pixel.
  cv::Sobel(u, gx, CV_32F, 1, 0, 3, 1.0 / 8, 0, cv::BORDER_REPLICATE);
  cv::Sobel(u, gy, CV_32F, 0, 1, 3, 1.0 / 8, 0, cv::BORDER_REPLICATE);
  cv::Mat magnitude;
  cv::magnitude(gx, gy, magnitude);
  // The structure tensor, smoothed: its orientation is stable where the gradient is noisy.
  cv::Mat jxx = gx.mul(gx), jxy = gx.mul(gy), jyy = gy.mul(gy);
  gx.release();
  gy.release();
  for (cv::Mat* m : {&jxx, &jxy, &jyy}) cv::GaussianBlur(*m, *m, cv::Size(), o.tensor_sigma);

  // Its doubled angle 2 e^o = atan2(2 jxy, jxx - jyy) as a unit vector gives cos^2 e^o =
  // (1 + cos 2e^o) / 2 and the tangent (-sin e^o, cos e^o) by the half-angle formulas, with
  // e^o in [0, pi) (so sin e^o >= 0, and cos e^o < 0 exactly where 2e^o passes pi). Written over
  // the tensor's own buffers: cos^2 into jyy, the tangent into jxx and jxy.
  LongEdges e;
  for (int y = 0; y < h; ++y) {
    float* txx = jxx.ptr<float>(y);
    float* txy = jxy.ptr<float>(y);
    float* tyy = jyy.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const float a = txx[x] - tyy[x], b = 2 * txy[x];
      const float r = std::sqrt(a * a + b * b);
      const float c2 = r > 0 ? a / r : 1.f;  // no gradient: e^o = 0, as atan2(0, 0)
      const float cs = std::min(1.f, std::max(0.f, 0.5f * (1 + c2)));
      txx[x] = -std::sqrt(1 - cs);
      txy[x] = b < 0 ? -std::sqrt(cs) : std::sqrt(cs);
      tyy[x] = cs;
    }
  }
  e.cos_squared = jyy;
  const cv::Mat& tangent_x = jxx;
  const cv::Mat& tangent_y = jxy;

  // Length: average the magnitude along the tangent with doubling steps, 3-tap averages at +-1,
  // +-2, +-4, ... px: about 2^passes px each way.
  cv::Mat s = magnitude.clone(), next(u.size(), CV_32F);
  for (int pass = 0; pass < o.length_passes; ++pass) {
    const float step = float(1 << pass);
    // Pixels farther than step + 1 from the border sample within the image: no clamping.
    const int margin = int(step) + 1;
    for (int y = 0; y < h; ++y) {
      const float* a = tangent_x.ptr<float>(y);
      const float* b = tangent_y.ptr<float>(y);
      const float* own = s.ptr<float>(y);
      float* out = next.ptr<float>(y);
      const bool inner_row = y >= margin && y < h - margin - 1;
      const int inner_begin = inner_row ? std::min(margin, w) : w;
      const int inner_end = inner_row ? std::max(inner_begin, w - margin - 1) : w;
      // The 3-tap average at x, with `at` the bilinear sampler (clamped or not).
      auto average = [&](int x, auto at) {
        const float dx = step * a[x], dy = step * b[x];
        out[x] = (own[x] + at(float(x) + dx, float(y) + dy) + at(float(x) - dx, float(y) - dy)) *
                 (1.f / 3);
      };
      const auto clamped = [&](float sx, float sy) { return sample(s, sx, sy); };
      const auto inside = [&](float sx, float sy) { return sample_inside(s, sx, sy); };
      for (int x = 0; x < inner_begin; ++x) average(x, clamped);
      for (int x = inner_begin; x < inner_end; ++x) average(x, inside);
      for (int x = inner_end; x < w; ++x) average(x, clamped);
    }
    std::swap(s, next);
  }
  // e': the geometric mean of the pixel's own magnitude and the mean along its edge, so that a
  // pixel on a long edge keeps its strength, a short strong edge (an eye, a nostril) keeps part of
  // it, and short weak texture edges fade.
  e.strength = s;
  const cv::Mat brightness = o.relative ? local_brightness(u) : cv::Mat();
  for (int y = 0; y < h; ++y) {
    const float* m = magnitude.ptr<float>(y);
    const float* light = o.relative ? brightness.ptr<float>(y) : nullptr;
    float* st = e.strength.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const float v = std::sqrt(m[x] * st[x]);
      st[x] = light ? 0.5f * v / std::max(light[x], float(kDarkest)) : v;
    }
  }
  return e;
}

}  // namespace mien::stylize
