// The grey version of an 8-bit BGR or grey image as 32-bit floats, for the image comparisons and
// the ratio images. Private to libfap.
#pragma once

#include <opencv2/imgproc.hpp>

namespace mien::fap::detail {

inline cv::Mat grey_float(const cv::Mat& image) {
  cv::Mat g = image;
  if (image.channels() == 3) cv::cvtColor(image, g, cv::COLOR_BGR2GRAY);
  cv::Mat f;
  g.convertTo(f, CV_32F);
  return f;
}

}  // namespace mien::fap::detail
