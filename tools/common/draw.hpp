// Drawing landmarks over an image.
#pragma once

#include <opencv2/core/mat.hpp>

#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::cli {

// The image (grey or colour) in colour with the scheme's contours and the points drawn on it.
cv::Mat draw_landmarks(const cv::Mat& image, const shape::Shape& s, const shape::Scheme& scheme,
                       const cv::Scalar& colour = {0, 255, 0});

}  // namespace mien::cli
