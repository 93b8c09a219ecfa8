#include "mien/fap/image_similarity.hpp"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "grey_float.hpp"
#include "mien/core/error.hpp"

namespace mien::fap {
namespace {

using detail::grey_float;

void check(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask, const char* fn) {
  if (a.empty() || a.size() != b.size() || a.type() != b.type() || mask.size() != a.size() ||
      mask.type() != CV_8U || a.depth() != CV_8U) {
    throw InvalidArgument(std::string(fn) + ": images and mask must be 8-bit and of one size");
  }
  if (cv::countNonZero(mask) == 0) throw InvalidArgument(std::string(fn) + ": the mask is empty");
}

// The mask's bounding box grown by `margin`, inside the image: all work happens there.
cv::Rect mask_box(const cv::Mat& mask, int margin) {
  const cv::Rect b = cv::boundingRect(mask);
  return cv::Rect(b.x - margin, b.y - margin, b.width + 2 * margin, b.height + 2 * margin) &
         cv::Rect(0, 0, mask.cols, mask.rows);
}

}  // namespace

double masked_ssim(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  check(a, b, mask, "masked_ssim");
  const double c1 = std::pow(0.01 * 255, 2), c2 = std::pow(0.03 * 255, 2);
  // The 11x11 window reaches 5 pixels out: work on the mask's box plus that margin.
  const cv::Rect box = mask_box(mask, 5);
  const cv::Mat x = grey_float(a(box)), y = grey_float(b(box));
  auto blur = [](const cv::Mat& m) {
    cv::Mat o;
    cv::GaussianBlur(m, o, cv::Size(11, 11), 1.5);
    return o;
  };
  const cv::Mat mx = blur(x), my = blur(y);
  const cv::Mat sxx = blur(x.mul(x)) - mx.mul(mx), syy = blur(y.mul(y)) - my.mul(my),
                sxy = blur(x.mul(y)) - mx.mul(my);
  cv::Mat num = (2 * mx.mul(my) + c1).mul(2 * sxy + c2);
  cv::Mat den = (mx.mul(mx) + my.mul(my) + c1).mul(sxx + syy + c2);
  cv::Mat ssim;
  cv::divide(num, den, ssim);
  return cv::mean(ssim, mask(box))[0];
}

double masked_psnr(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  check(a, b, mask, "masked_psnr");
  const cv::Rect box = mask_box(mask, 0);
  cv::Mat d;
  cv::absdiff(a(box), b(box), d);
  d.convertTo(d, CV_64F);
  d = d.mul(d);
  const cv::Scalar m = cv::mean(d, mask(box));
  double mse = 0;
  for (int c = 0; c < a.channels(); ++c) mse += m[c];
  mse /= a.channels();
  if (mse <= 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

double masked_normalised_mad(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  check(a, b, mask, "masked_normalised_mad");
  const cv::Rect box = mask_box(mask, 0);
  const cv::Mat m = mask(box);
  auto normalised = [&](const cv::Mat& image) {
    const cv::Mat g = grey_float(image(box));
    cv::Scalar mean, sd;
    cv::meanStdDev(g, mean, sd, m);
    return cv::Mat((g - mean[0]) / std::max(sd[0], 1e-6));
  };
  cv::Mat diff;
  cv::absdiff(normalised(a), normalised(b), diff);
  return cv::mean(diff, m)[0];
}

}  // namespace mien::fap
