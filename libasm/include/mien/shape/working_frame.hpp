// The search and the training both run on a crop of the image rescaled so that the face has a
// fixed size (ProfileOptions::face_rms_px): profile models are then independent of photo size.
#pragma once

#include <opencv2/core/mat.hpp>

#include "mien/shape/shape.hpp"

namespace mien::shape {

struct WorkingFrame {
  double scale = 1.0;  // working pixels per image pixel
  cv::Point2d origin;  // image coordinates of the crop's top-left pixel
  cv::Mat image;       // CV_32F grey crop at the working resolution

  Shape to_working(const Shape& s) const;
  Shape to_image(const Shape& s) const;
};

// A crop around `estimate` (its box grown by `margin` times its larger side on every side),
// rescaled so that the estimate's RMS radius becomes face_rms_px. `gray` is 8-bit.
WorkingFrame make_working_frame(const cv::Mat& gray, const Shape& estimate, double face_rms_px,
                                double margin = 0.35);

}  // namespace mien::shape
