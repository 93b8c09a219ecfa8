// The opened mouth of a neutral face that shows its own teeth (or interior): the teeth stay with
// the upper lip and the cavity opens below them (mouth.cpp decides when).
#pragma once

#include <opencv2/core.hpp>

#include "mien/shape/shape.hpp"
#include "neutral_mouth.hpp"

namespace mien::fap::detail {

// Openings whose mean height (area / the inner-lip corners' distance) is under this (px) are left
// as warped: the seam between meeting lips is in the warped texture already, and shading a
// sub-pixel band drew a hard stepped black line between them.
constexpr double kMinOpeningHeight = 1.5;
// The feathered edge of a shaded opening: a Gaussian of max(kFeatherMinSigma,
// kFeatherSigmaPerDepth * the opening's depth) px, then gained by kFeatherGain and clipped at 1.
constexpr double kFeatherMinSigma = 0.7;
constexpr double kFeatherSigmaPerDepth = 0.12;
constexpr double kFeatherGain = 1.5;

// A neutral mouth that shows its teeth, opened wider by the expression, keeps them as they are:
// the neutral opening goes with the upper lip at its own height (stretched only along the mouth,
// as it widens), as the upper teeth stay with the skull when the jaw drops, and where the
// expression opens wider than the neutral, the rest down to the lower lip is the dark cavity.
// Returns the pixels changed. Filling such a mouth with the learned interior replaced the person's
// own teeth (the astronaut's surprise: a flat dark opening with a hard edge; her smile: the learned
// teeth squeezed into a mottled band), and the plain warp stretched them to the new height.
int part_own_teeth(cv::Mat& warped, const cv::Mat& photo, const shape::Shape& neutral,
                   const shape::Shape& expressed, const shape::Contour& inner,
                   const shape::Contour* outer, const cv::Scalar& tone, const MouthRegion& m);

}  // namespace mien::fap::detail
