#include "mien/stylize/portrait_filter.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"

namespace mien::stylize {
namespace {

// The [lo, hi] percentile values of `m` (CV_32F), from a 4096-bin histogram.
std::pair<float, float> percentiles(const cv::Mat& m, double lo_q, double hi_q) {
  double mn = 0, mx = 0;
  cv::minMaxLoc(m, &mn, &mx);
  if (mx - mn < 1e-12) return {float(mn), float(mx)};
  const int bins = 4096;
  std::vector<int> hist(bins, 0);
  const double scale = (bins - 1) / (mx - mn);
  for (int y = 0; y < m.rows; ++y) {
    const float* p = m.ptr<float>(y);
    for (int x = 0; x < m.cols; ++x) ++hist[int((p[x] - mn) * scale)];
  }
  const double total = double(m.total());
  auto at = [&](double q) {
    double acc = 0;
    for (int b = 0; b < bins; ++b) {
      acc += hist[b];
      if (acc >= q * total) return float(mn + b / scale);
    }
    return float(mx);
  };
  return {at(lo_q), at(hi_q)};
}

// Fits the channels into [0, limit] without clipping artefacts: if the solution overshoots, one
// linear map (shared by the channels) brings the 0.05% / 99.95% percentiles inside; only the rest
// is clipped.
double fit_range(std::vector<cv::Mat>& channels, float limit) {
  float lo = 0, hi = limit;
  for (const auto& c : channels) {
    const auto [a, b] = percentiles(c, 0.0005, 0.9995);
    lo = std::min(lo, a);
    hi = std::max(hi, b);
  }
  if (lo >= 0 && hi <= limit) return 1.0;
  const double scale = limit / double(hi - lo);
  for (auto& c : channels) c = (c - lo) * scale;
  return scale;
}

}  // namespace

void PortraitOptions::validate() const {
  // Finite and within what the filter can use: an infinite c2 or a vanishing sigma once gave
  // black portraits without a word.
  const char* w = "PortraitOptions";
  check(c1 >= 0 && c1 <= 1e3, w, "c1", c1, "0..1000");
  check(c2 >= 1 && c2 <= 100, w, "c2", c2, "1..100");
  check(sigma >= 1e-6 && sigma <= 10, w, "sigma", sigma, "1e-06..10");
  if (c1 == 0 && solver.kind == SolverKind::kPcg)
    throw InvalidArgument("c1 = 0 leaves the PCG system singular; use c1 > 0 or the dct solver");
  edges.validate();
  solver.validate();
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
    const float* th = e.orientation.ptr<float>(y);
    const float* s = e.strength.ptr<float>(y);
    float* gx = c.gx.ptr<float>(y);
    float* gy = c.gy.ptr<float>(y);
    for (int x = 0; x < u.cols; ++x) {
      const float n = float(o.c2) * (1.f - std::exp(-s[x] * s[x] * inv));
      const float cs = std::cos(th[x]);
      gx[x] *= cs * cs * n;
      gy[x] *= (1.f - cs * cs) * n;
    }
  }
  return c;
}

PortraitResult stylize(const cv::Mat& image, const PortraitOptions& o) {
  o.validate();
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw InvalidArgument("stylize: the image must be 8-bit grey or BGR");
  PortraitResult r;
  cv::Mat f;
  image.convertTo(f, CV_32F, 1.0 / 255);
  std::vector<cv::Mat> channels;
  cv::Mat luminance;
  const bool colour = image.channels() == 3;
  if (colour && o.colour == ColourMode::kLuminance) {
    // Luma and chroma (YCrCb, Rec. 601): linear, so no per-process table set-up as for L*a*b*.
    cv::Mat ycc;
    cv::cvtColor(f, ycc, cv::COLOR_BGR2YCrCb);
    cv::split(ycc, channels);
    luminance = channels[0];
  } else if (colour) {
    cv::split(f, channels);
    cv::cvtColor(f, luminance, cv::COLOR_BGR2GRAY);
  } else {
    channels = {f};
    luminance = f;
  }
  const LongEdges edges = detect_long_edges(luminance, o.edges);
  const size_t solved = colour && o.colour == ColourMode::kLuminance ? 1 : channels.size();
  std::vector<cv::Mat> out(channels.begin(), channels.begin() + solved);
  for (size_t k = 0; k < solved; ++k) {
    out[k] = solve(portrait_constraints(channels[k], edges, o), o.solver, &r.solve);
  }
  r.range_scale = fit_range(out, 1.0f);
  for (size_t k = 0; k < solved; ++k) channels[k] = out[k];
  cv::Mat merged;
  if (colour && o.colour == ColourMode::kLuminance) {
    cv::merge(channels, merged);
    cv::cvtColor(merged, merged, cv::COLOR_YCrCb2BGR);
  } else {
    cv::merge(channels, merged);
  }
  merged.convertTo(r.image, CV_8U, 255.0);
  return r;
}

}  // namespace mien::stylize
