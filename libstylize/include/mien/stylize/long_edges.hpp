// The long-edge detector the portrait filter needs (after GradientShop's long edges): the edge
// orientation e^o, and a length-aware edge strength e' that grows with the length of the
// connected edge through a pixel, so that short texture edges fade and long contours stay.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <opencv2/core.hpp>

namespace mien::stylize {

struct LongEdgeOptions {
  double blur_sigma = 1.0;    // pre-smoothing of the luminance, px
  double tensor_sigma = 1.5;  // smoothing of the structure tensor (orientation), px
  int length_passes = 3;      // the tangent integration reaches about 2^passes px each way
  // Weber contrast: e' divided by the local brightness (the luminance blurred over 8 px, at least
  // 0.15) and times 0.5, so that an edge on dark skin counts as much as the same contrast on
  // light skin (with absolute gradients a dark face's outlines fell below sigma and were
  // flattened). false: e' in absolute luminance units, as eq 14 writes it.
  bool relative = true;
  void validate() const;
};

struct LongEdges {
  // cos^2(e^o), e^o the direction of the gradient across the edge (CV_32F): what eq 14 uses
  // (sin^2 = 1 - cos^2), taken straight from the structure tensor's doubled angle, with no
  // trigonometry per pixel.
  cv::Mat cos_squared;
  // e': sqrt(|grad u| * the mean |grad u| along the edge's tangent through the pixel), CV_32F.
  cv::Mat strength;
};

// `luminance`: CV_32F, one channel (values in [0, 1] for the filter's default sigma).
LongEdges detect_long_edges(const cv::Mat& luminance, const LongEdgeOptions& options = {});

}  // namespace mien::stylize
