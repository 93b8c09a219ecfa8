// The descriptor table: one row per kind, each defined in its own descriptor_<kind>.cpp.
#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"
#include "mien/shape/descriptor.hpp"

namespace mien::shape {

extern const Descriptor kNormalDescriptor;
extern const Descriptor kPatchDescriptor;
extern const Descriptor kHogDescriptor;

const Descriptor& descriptor(DescriptorKind kind) {
  for (const Descriptor* d : {&kNormalDescriptor, &kPatchDescriptor, &kHogDescriptor})
    if (d->kind == kind) return *d;
  throw InvalidArgument("descriptor: no table row for kind " + std::to_string(int(kind)));
}

double PointProfileModel::mahalanobis(const Eigen::VectorXd& g) const {
  const Eigen::VectorXd d = g - mean;
  if (inverse_cov.cols() == 1) return d.dot(inverse_cov.col(0).cwiseProduct(d));
  return d.dot(inverse_cov * d);
}

std::vector<cv::Mat> build_pyramid(const cv::Mat& gray_float, int levels) {
  if (gray_float.type() != CV_32F) throw InvalidArgument("build_pyramid: image must be CV_32F");
  std::vector<cv::Mat> pyr{gray_float};
  for (int l = 1; l < levels; ++l) {
    cv::Mat down;
    if (pyr.back().cols < 8 || pyr.back().rows < 8) {
      down = pyr.back().clone();
    } else {
      cv::pyrDown(pyr.back(), down);
    }
    pyr.push_back(down);
  }
  return pyr;
}

}  // namespace mien::shape
