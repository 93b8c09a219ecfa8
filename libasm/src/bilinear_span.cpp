#include "bilinear_span.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace mien::shape::detail {

namespace {

// The sample at (x0 + tx, y0 + ty), its neighbours clamped into the image.
float replicated_sample(const cv::Mat& src, int x0, int y0, float tx, float ty) {
  const int w = src.cols, h = src.rows;
  const int xa = std::clamp(x0, 0, w - 1), xb = std::clamp(x0 + 1, 0, w - 1);
  const float* r0 = src.ptr<float>(std::clamp(y0, 0, h - 1));
  const float* r1 = src.ptr<float>(std::clamp(y0 + 1, 0, h - 1));
  const float top = r0[xa] + tx * (r0[xb] - r0[xa]);
  const float bottom = r1[xa] + tx * (r1[xb] - r1[xa]);
  return top + ty * (bottom - top);
}

constexpr int kFractionBits = 16;
constexpr double kOne = 1 << kFractionBits;
constexpr int32_t kFractionMask = (1 << kFractionBits) - 1;
constexpr double kFixedLimit = 30000.0;  // |coordinate| that 16.16 fixed point holds with room

}  // namespace

void bilinear_span(const cv::Mat& src, const Similarity& to_src, int y, int begin, int end,
                   float* out) {
  if (end <= begin) return;
  // Along a row the source point moves by (a, b) per pixel.
  const double sx = to_src.a * begin - to_src.b * y + to_src.tx;
  const double sy = to_src.b * begin + to_src.a * y + to_src.ty;
  const double ex = sx + to_src.a * (end - 1 - begin), ey = sy + to_src.b * (end - 1 - begin);
  const bool fixed =
      std::max({std::fabs(sx), std::fabs(sy), std::fabs(ex), std::fabs(ey)}) < kFixedLimit &&
      src.cols < kFixedLimit && src.rows < kFixedLimit;
  if (!fixed) {  // far outside any frame a face makes: exact, slowly
    for (int x = begin; x < end; ++x) {
      const double px = sx + to_src.a * (x - begin), py = sy + to_src.b * (x - begin);
      const double fx = std::floor(px), fy = std::floor(py);
      out[x - begin] = replicated_sample(src, int(fx), int(fy), float(px - fx), float(py - fy));
    }
    return;
  }
  // 16.16 fixed point (an arithmetic shift floors negative coordinates too), stepped from the
  // row's column 0 so that a pixel's sample does not depend on where its span begins: across a
  // 1000-pixel row it drifts by at most 0.008 pixel from the exact coordinates.
  const int32_t dx = int32_t(std::lround(to_src.a * kOne)),
                dy = int32_t(std::lround(to_src.b * kOne));
  int32_t X = int32_t(std::lround((to_src.tx - to_src.b * y) * kOne) + int64_t(begin) * dx);
  int32_t Y = int32_t(std::lround((to_src.ty + to_src.a * y) * kOne) + int64_t(begin) * dy);
  const float per_unit = float(1.0 / kOne);
  const size_t step = src.step1();
  const float* base = src.ptr<float>(0);
  const unsigned last_x = unsigned(src.cols - 1), last_y = unsigned(src.rows - 1);
  for (int i = 0; i < end - begin; ++i, X += dx, Y += dy) {
    const int x0 = X >> kFractionBits, y0 = Y >> kFractionBits;
    const float tx = float(X & kFractionMask) * per_unit, ty = float(Y & kFractionMask) * per_unit;
    if (unsigned(x0) < last_x && unsigned(y0) < last_y) {  // all four neighbours inside
      const float* r0 = base + size_t(y0) * step + x0;
      const float* r1 = r0 + step;
      const float top = r0[0] + tx * (r0[1] - r0[0]);
      const float bottom = r1[0] + tx * (r1[1] - r1[0]);
      out[i] = top + ty * (bottom - top);
    } else {
      out[i] = replicated_sample(src, x0, y0, tx, ty);
    }
  }
}

}  // namespace mien::shape::detail
