// Image similarity inside a mask, for judging a synthesised expression photo against the real one.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <opencv2/core.hpp>

namespace mien::fap {

// Mean SSIM (Wang et al. 2004: 11x11 Gaussian window, sigma 1.5, K1 0.01, K2 0.03, L 255) of the
// grey versions of `a` and `b` over the non-zero pixels of `mask`.
double masked_ssim(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask);

// PSNR in dB (peak 255) over the masked pixels and all channels; +inf for identical images.
double masked_psnr(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask);

// Mean absolute difference of the grey versions of `a` and `b` over the masked pixels, each first
// normalised to zero mean and unit standard deviation there (so that exposure and contrast do not
// count): 0 for identical images, about 1.13 for independent noise.
double masked_normalised_mad(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask);

}  // namespace mien::fap
