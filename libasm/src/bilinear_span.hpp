// Bilinear resampling of a grey float image under a similarity, one row span at a time: what the
// working frames are made with, only where they are read.
#pragma once

#include <opencv2/core/mat.hpp>

#include "mien/shape/similarity.hpp"

namespace mien::shape::detail {

// out[x - begin] = src at to_src(x, y) for x in [begin, end), by bilinear interpolation between
// the four pixels around it (pixel (i, j) at coordinates (i, j), as cv::warpAffine places them);
// samples beyond the border repeat it (cv::BORDER_REPLICATE). `src` is CV_32FC1. The weights
// are exact to 2^-16 of a pixel (cv::warpAffine rounds them to 1/32).
void bilinear_span(const cv::Mat& src, const Similarity& to_src, int y, int begin, int end,
                   float* out);

}  // namespace mien::shape::detail
