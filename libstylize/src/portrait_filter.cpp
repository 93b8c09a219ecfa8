#include "mien/stylize/portrait_filter.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"
#include "mien/core/gamut.hpp"

namespace mien::stylize {
namespace {

constexpr float kHaloTolerance = 2.0f / 255;  // what the guard allows beyond the local range

// Keeps each pixel within the range the input has around it (radius `radius` px, plus
// `tolerance`): exaggerated edge gradients integrate to a step larger than the input's, which the
// data term pays back in a band beside the edge, a light halo on the bright side and a dark one on
// the other. Clamped, the band takes the value of its own side and the edge stays steep.
void guard_local_range(cv::Mat& solved, const cv::Mat& input, int radius, float tolerance) {
  const cv::Mat window =
      cv::getStructuringElement(cv::MORPH_RECT, {2 * radius + 1, 2 * radius + 1});
  cv::Mat local_max, local_min;
  cv::dilate(input, local_max, window, {-1, -1}, 1, cv::BORDER_REPLICATE);
  cv::erode(input, local_min, window, {-1, -1}, 1, cv::BORDER_REPLICATE);
  for (int y = 0; y < solved.rows; ++y) {
    float* v = solved.ptr<float>(y);
    const float* hi = local_max.ptr<float>(y);
    const float* lo = local_min.ptr<float>(y);
    for (int x = 0; x < solved.cols; ++x)
      v[x] = std::max(std::min(v[x], hi[x] + tolerance), lo[x] - tolerance);
  }
}

// Rec. 601 luma and chroma as cv::cvtColor's COLOR_BGR2YCrCb of a float image in [0, 1]
// (modules/imgproc colour conversion: Cr = (R - Y) 0.713 + 0.5, Cb = (B - Y) 0.564 + 0.5), and
// back.
constexpr float kYr = 0.299f, kYg = 0.587f, kYb = 0.114f, kCr = 0.713f, kCb = 0.564f;
constexpr float kRcr = 1.403f, kGcr = -0.714f, kGcb = -0.344f, kBcb = 1.773f;

cv::Mat luma_601(const cv::Mat& bgr) {
  cv::Mat y(bgr.size(), CV_32F);
  for (int r = 0; r < bgr.rows; ++r) {
    const uchar* p = bgr.ptr<uchar>(r);
    float* out = y.ptr<float>(r);
    for (int x = 0; x < bgr.cols; ++x, p += 3)
      out[x] = (kYb * p[0] + kYg * p[1] + kYr * p[2]) * (1.f / 255);
  }
  return y;
}

// The 8-bit BGR image with the luma `filtered` and the chroma of `bgr`: the chroma is computed
// again per pixel rather than kept in two float planes (8 MB a megapixel, touched once).
cv::Mat with_luma(const cv::Mat& bgr, const cv::Mat& filtered) {
  cv::Mat out(bgr.size(), CV_8UC3);
  for (int r = 0; r < bgr.rows; ++r) {
    const uchar* p = bgr.ptr<uchar>(r);
    const float* fy = filtered.ptr<float>(r);
    uchar* q = out.ptr<uchar>(r);
    for (int x = 0; x < bgr.cols; ++x, p += 3, q += 3) {
      const float b = p[0] * (1.f / 255), g = p[1] * (1.f / 255), red = p[2] * (1.f / 255);
      const float y = kYb * b + kYg * g + kYr * red;
      const float cr = (red - y) * kCr, cb = (b - y) * kCb;
      const float vb = (fy[x] + kBcb * cb) * 255.f, vg = (fy[x] + kGcr * cr + kGcb * cb) * 255.f,
                  vr = (fy[x] + kRcr * cr) * 255.f;
      if (std::min({vb, vg, vr}) >= 0.f && std::max({vb, vg, vr}) <= 255.f) {
        q[0] = cv::saturate_cast<uchar>(vb);
        q[1] = cv::saturate_cast<uchar>(vg);
        q[2] = cv::saturate_cast<uchar>(vr);
        continue;
      }
      // Out of gamut: the chroma shrinks until it fits, so that the hue stays (gamut.hpp).
      const double luma = std::clamp(double(fy[x]) * 255.0, 0.0, 255.0);
      const double diff[3] = {vb - fy[x] * 255.0, vg - fy[x] * 255.0, vr - fy[x] * 255.0};
      const double k = chroma_fit(luma, diff, 3);
      for (int c = 0; c < 3; ++c) q[c] = cv::saturate_cast<uchar>(luma + k * diff[c]);
    }
  }
  return out;
}

}  // namespace

void PortraitOptions::validate() const {
  // Finite and within what the filter can use: an infinite c2 or a vanishing sigma once gave
  // black portraits without a word.
  const char* w = "PortraitOptions";
  check(c1 >= 0 && c1 <= 1e3, w, "c1", c1, "0..1000");
  check(c2 >= 1 && c2 <= 100, w, "c2", c2, "1..100");
  check(sigma >= 1e-6 && sigma <= 10, w, "sigma", sigma, "1e-06..10");
  check(halo_radius >= 0 && halo_radius <= 64, w, "halo_radius", halo_radius, "0..64");
  check(reference_pixels >= 0 && reference_pixels <= 1e10, w, "reference_pixels", reference_pixels,
        "0..1e10");
  if (c1 == 0 && solver.kind == SolverKind::kPcg)
    throw InvalidArgument("c1 = 0 leaves the PCG system singular; use c1 > 0 or the dct solver");
  edges.validate();
  solver.validate();
}

PortraitOptions portrait_style(PortraitStyle style) {
  // Chosen by looking at the demo face and London faces at full size (docs/design-notes.md).
  PortraitOptions o;
  switch (style) {
    case PortraitStyle::kSoft:
      o.c1 = 0.05, o.c2 = 1.5, o.sigma = 0.012;
      break;
    case PortraitStyle::kPortrait:
      break;
    case PortraitStyle::kSketch:
      o.c1 = 0.02, o.c2 = 3.0, o.sigma = 0.045, o.grey = true;
      break;
  }
  return o;
}

Constraints portrait_constraints(const cv::Mat& u, const LongEdges& e, const PortraitOptions& o) {
  Constraints c;
  c.d = u;
  c.wd = cv::Mat(u.size(), CV_32F, cv::Scalar(o.c1));
  c.wx = cv::Mat(u.size(), CV_32F, cv::Scalar(1.0));
  c.wy = c.wx;
  forward_differences(u, c.gx, c.gy);
  const float inv = float(1.0 / (2.0 * o.sigma * o.sigma));
  for (int y = 0; y < u.rows; ++y) {
    const float* cs = e.cos_squared.ptr<float>(y);
    const float* s = e.strength.ptr<float>(y);
    float* gx = c.gx.ptr<float>(y);
    float* gy = c.gy.ptr<float>(y);
    for (int x = 0; x < u.cols; ++x) {
      const float n = float(o.c2) * (1.f - std::exp(-s[x] * s[x] * inv));
      gx[x] *= cs[x] * n;
      gy[x] *= (1.f - cs[x]) * n;
    }
  }
  return c;
}

PortraitResult stylize(const cv::Mat& image, const PortraitOptions& options) {
  options.validate();
  PortraitOptions o = options;
  if (o.reference_pixels > 0 && !image.empty())
    o.c1 = std::min(1e3, o.c1 * o.reference_pixels / double(image.total()));
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw InvalidArgument("stylize: the image must be 8-bit grey or BGR");
  PortraitResult r;
  const bool colour = image.channels() == 3;
  if (colour && o.colour == ColourMode::kLuminance) {
    // Luma and chroma (YCrCb, Rec. 601): linear, so no per-process table set-up as for L*a*b*.
    // Only the luma is filtered; the chroma is the input's, recombined pixel by pixel.
    const cv::Mat luminance = luma_601(image);
    cv::Mat filtered =
        solve(portrait_constraints(luminance, detect_long_edges(luminance, o.edges), o), o.solver,
              &r.solve);
    if (o.halo_radius > 0) guard_local_range(filtered, luminance, o.halo_radius, kHaloTolerance);
    if (o.grey) {
      cv::Mat grey;
      filtered.convertTo(grey, CV_8U, 255.0);
      cv::cvtColor(grey, r.image, cv::COLOR_GRAY2BGR);
    } else {
      r.image = with_luma(image, filtered);
    }
    return r;
  }
  cv::Mat f;
  image.convertTo(f, CV_32F, 1.0 / 255);
  std::vector<cv::Mat> channels;
  cv::Mat luminance;
  if (colour) {
    cv::split(f, channels);
    cv::cvtColor(f, luminance, cv::COLOR_BGR2GRAY);
  } else {
    channels = {f};
    luminance = f;
  }
  const LongEdges edges = detect_long_edges(luminance, o.edges);
  for (auto& channel : channels) {
    cv::Mat out = solve(portrait_constraints(channel, edges, o), o.solver, &r.solve);
    if (o.halo_radius > 0) guard_local_range(out, channel, o.halo_radius, kHaloTolerance);
    channel = out;  // within [0, 1] up to the tolerance: the 8-bit conversion clips
  }
  cv::Mat merged;
  if (colour && o.grey) {
    // The filtered channels' luma, in every channel.
    cv::Mat y;
    cv::merge(channels, merged);
    cv::cvtColor(merged, y, cv::COLOR_BGR2GRAY);
    cv::merge(std::vector<cv::Mat>{y, y, y}, merged);
  } else {
    cv::merge(channels, merged);
  }
  merged.convertTo(r.image, CV_8U, 255.0);
  return r;
}

}  // namespace mien::stylize
