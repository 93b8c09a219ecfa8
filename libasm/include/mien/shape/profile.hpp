// Grey-level profiles along the contour normals (Cootes et al. 1995, section 5; the paper's
// fitting step 2): normalised derivative profiles, one Gaussian model per point and level.
#pragma once

#include <opencv2/core/mat.hpp>
#include <vector>

#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::shape {

// What is sampled around each point.
enum class ProfileKind {
  kNormal,  // the paper's: 1D normalised derivative profile along the contour normal, full
            // covariance, search along the normal
  kPatch,   // a 2D patch of image gradients (gx, gy) around the point, L2-normalised, diagonal
            // covariance, search over a square of offsets
};
const char* to_string(ProfileKind k);
ProfileKind profile_kind_from_string(const std::string& s);

struct ProfileOptions {
  ProfileKind kind = ProfileKind::kPatch;
  int levels = 3;                // image pyramid levels (level 0 is the working resolution)
  int half_length = 4;           // k: a profile has 2k+1 samples (a patch (2k+1)^2 pixels)
  int search_half_length = 3;    // m: candidate offsets -m..m (along the normal, or in x and y)
  double face_rms_px = 60.0;     // the working resolution: RMS radius of the face in pixels
  double regularisation = 0.05;  // added to the covariance diagonal, times its mean variance
  void validate() const;
  // Length of one profile or patch descriptor.
  int descriptor_length() const;
};

// Unit normals of every point, from its neighbours on the scheme's contours (points on no contour
// point away from the centroid).
std::vector<cv::Point2d> contour_normals(const Shape& s, const Scheme& scheme);

// The image pyramid the search runs on: float grey levels, each half the size of the last.
std::vector<cv::Mat> build_pyramid(const cv::Mat& gray_float, int levels);

// Samples the derivative profile of length 2k+1 centred at every offset c in -m..m along the
// normal at p: out has (2m+1) rows and 2k+1 columns, each row normalised by its absolute sum.
void sample_profiles(const cv::Mat& level_image, cv::Point2d p, cv::Point2d normal, int k, int m,
                     Eigen::MatrixXd& out);

struct PointProfileModel {
  Eigen::VectorXd mean;  // descriptor_length()
  // kNormal: the full inverse covariance; kPatch: a single column of inverse variances.
  Eigen::MatrixXd inverse_cov;
  double mahalanobis(const Eigen::VectorXd& g) const;
};

// The gradient images a patch descriptor reads, for one pyramid level.
struct GradientImage {
  cv::Mat gx, gy;  // CV_32F
};
GradientImage gradient_image(const cv::Mat& level_image);
// The L2-normalised (gx, gy) patch of half size k centred on pixel (cx, cy); `out` holds
// 2 (2k+1)^2 values. Pixels outside the image repeat the border.
void patch_descriptor(const GradientImage& g, int cx, int cy, int k, double* out);

struct ProfileModel {
  ProfileOptions options;
  // levels x points
  std::vector<std::vector<PointProfileModel>> models;
  int n_levels() const { return static_cast<int>(models.size()); }
};

// Builds the Gaussian models from samples[level][point] = rows of profiles.
ProfileModel build_profile_model(const std::vector<std::vector<Eigen::MatrixXd>>& samples,
                                 const ProfileOptions& options);

}  // namespace mien::shape
