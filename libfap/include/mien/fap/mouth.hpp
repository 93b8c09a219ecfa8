// The opened mouth. Warping a closed neutral mouth into an open one stretches the thin band of lip
// between the inner lip contours over the whole opening; instead the opening is shaded as an oral
// cavity: a dark tone taken from the lips, darkest in the middle, with feathered edges, blended in
// by how much the opening grew (1 - neutral area / expression area).
#pragma once

#include <opencv2/core.hpp>

#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::fap {

struct MouthFill {
  bool applied = false;
  double neutral_area = 0.0, expression_area = 0.0;  // inner-lip polygon areas, px^2
  double strength = 0.0;                             // blend factor in [0, 1]
};

// Shades the inner-mouth polygon of `expressed` in `image` (the warped photo, 8-bit BGR or grey)
// when it opened by more than `min_growth` (relative area). Uses the scheme's contour named
// "inner_lips" (and "outer_lips" for the lip colour); does nothing when the scheme has none.
MouthFill fill_open_mouth(cv::Mat& image, const shape::Scheme& scheme, const shape::Shape& neutral,
                          const shape::Shape& expressed, double min_growth = 0.15);

}  // namespace mien::fap
