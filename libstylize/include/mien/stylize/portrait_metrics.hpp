// What a viewer sees of a portrait, as numbers: the tone kept, the fine texture flattened, the
// long outlines' contrast, and halos (values beyond what the input had nearby). The issue
// "Portraits II" states its aims in these terms; tests assert them on real faces.
// Thread-safety: pure functions; safe from any number of threads.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace mien::stylize {

struct PortraitMetrics {
  // |mean luma of the output - of the input| inside the mask, in 8-bit grey levels.
  double tone_shift = 0;
  // Flat places (the half of the mask's pixels with the weakest long-edge strength e'): the energy
  // of the fine texture (luma minus its Gaussian blur of 2 px) kept, output over input.
  double flat_texture = 0;
  // Strong edges (the tenth of the mask's pixels with the strongest e'): the mean gradient
  // magnitude of the output's luma over the input's.
  double edge_contrast = 0;
  // Halo: the fraction of the mask's pixels whose output luma lies more than 4 grey levels above
  // the input's largest, or below its smallest, within 9 x 9 pixels, and the largest such excess
  // in grey levels.
  double halo_fraction = 0;
  double halo_max = 0;
};

// `input`, `output`: 8-bit grey or BGR of one size; `mask`: 8-bit, non-zero where to measure
// (empty: the whole image). Throws InvalidArgument for mismatched images or an empty mask.
PortraitMetrics measure_portrait(const cv::Mat& input, const cv::Mat& output,
                                 const cv::Mat& mask = cv::Mat());

// The mask the metrics are measured in for a face: 255 inside the convex hull of its landmarks.
// Throws InvalidArgument for fewer than three points.
cv::Mat face_hull_mask(const cv::Size& size, const std::vector<cv::Point2f>& landmarks);

}  // namespace mien::stylize
