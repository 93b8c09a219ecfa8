// What the ASM reads around each landmark (the paper's fitting step 2): a descriptor kind is one
// row of a small table (name, length, covariance, feature image, sampling, search), so that a new
// kind is one new source file and one row in descriptor_table.cpp (docs/design-notes.md).
// Thread-safety: the table is constant; every function is pure.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "mien/core/enum_names.hpp"
#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::shape {

enum class DescriptorKind {
  kNormal,  // the paper's: 1D normalised derivative profile along the contour normal, full
            // covariance, search along the normal (descriptor_normal.cpp)
  kPatch,   // a 2D patch of image gradients (gx, gy) around the point, L2-normalised, diagonal
            // covariance, search over a square of offsets (descriptor_patch.cpp)
  kHog,     // histograms of gradient orientation (8 signed bins) in a 4x4 grid of cells of
            // k/2 px around the point (as SIFT/HOG, and Stasm's HAT descriptors), L2-normalised,
            // clipped at 0.2 and renormalised; diagonal covariance, square search
            // (descriptor_hog.cpp)
};
inline constexpr EnumNames<DescriptorKind, 3> kDescriptorKindNames{
    {{DescriptorKind::kNormal, "normal"},
     {DescriptorKind::kPatch, "patch"},
     {DescriptorKind::kHog, "hog"}}};
MIEN_ENUM_FUNCTIONS(DescriptorKind, kDescriptorKindNames, descriptor_kind_from_string,
                    "descriptor kind")

// The Gaussian model of one point's descriptors at one level.
struct PointProfileModel {
  Eigen::VectorXd mean;  // the descriptor's length
  // Covariance::kFull: the full inverse covariance; kDiagonal: one column of inverse variances.
  Eigen::MatrixXd inverse_cov;
  double mahalanobis(const Eigen::VectorXd& g) const;
};

// What a descriptor reads at one pyramid level, prepared once per level: the image itself
// (kNormal), its gradients (kPatch), or, for kHog, the histogram of every cell-sized square
// already summed: cells(y, x) holds the kHogBins sums over the square whose top-left pixel is
// (x, y), interleaved, so that a descriptor is 16 reads of 8 contiguous floats.
struct FeatureImage {
  DescriptorKind kind = DescriptorKind::kPatch;
  cv::Mat image;   // kNormal: the level image (CV_32F)
  cv::Mat gx, gy;  // 2D kinds: CV_32F gradients
  cv::Mat cells;   // kHog: h x (w * kHogBins) CV_32F
  int cell = 0;    // kHog: cell side, px
};

enum class Covariance { kFull, kDiagonal };

struct Descriptor {
  DescriptorKind kind;
  // Values in one descriptor of half size k.
  int (*length)(int k);
  Covariance covariance;
  FeatureImage (*prepare)(const cv::Mat& level_image, int k);
  // Training: the descriptor of every point of `at_level` (level coordinates) into the rows of
  // `rows` (points x length).
  void (*sample)(const FeatureImage& f, const Shape& at_level, const Scheme& scheme, int k,
                 Eigen::MatrixXd& rows);
  // Search: every point moved to the offset within -m..m whose descriptor is nearest its model.
  Shape (*search)(const FeatureImage& f, const std::vector<PointProfileModel>& models,
                  const Shape& x, const Scheme& scheme, int k, int m);
};

const Descriptor& descriptor(DescriptorKind kind);

// The image pyramid the search runs on: float grey levels, each half the size of the last.
std::vector<cv::Mat> build_pyramid(const cv::Mat& gray_float, int levels);

// kNormal's parts, exposed for tests. Unit normals of every point, from its neighbours on the
// scheme's contours (points on no contour point away from the centroid).
std::vector<cv::Point2d> contour_normals(const Shape& s, const Scheme& scheme);
// The derivative profile of length 2k+1 centred at every offset c in -m..m along the normal at p:
// out has (2m+1) rows and 2k+1 columns, each row normalised by its absolute sum.
void sample_profiles(const cv::Mat& level_image, cv::Point2d p, cv::Point2d normal, int k, int m,
                     Eigen::MatrixXd& out);

// kHog's geometry.
constexpr int kHogBins = 8;
constexpr int kHogCells = 4;  // cells per side
inline int hog_cell_size(int k) { return k / 2 > 1 ? k / 2 : 1; }

}  // namespace mien::shape
