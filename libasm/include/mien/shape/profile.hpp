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
  kHog,     // histograms of gradient orientation (8 signed bins) in a 4x4 grid of cells of
            // k/2 px around the point (as SIFT/HOG, and Stasm's HAT descriptors), L2-normalised,
            // clipped at 0.2 and renormalised; diagonal covariance, square search
};
const char* to_string(ProfileKind k);
ProfileKind profile_kind_from_string(const std::string& s);

struct ProfileOptions {
  ProfileKind kind = ProfileKind::kHog;
  int levels = 3;  // image pyramid levels (level 0 is the working resolution)
  // k: a profile has 2k+1 samples, a patch (2k+1)^2 pixels, a kHog descriptor 4x4 cells of k/2
  // pixels (k = 16: 32 x 32 pixels)
  int half_length = 16;
  int search_half_length = 3;    // m: candidate offsets -m..m (along the normal, or in x and y)
  double face_rms_px = 80.0;     // the working resolution: RMS radius of the face in pixels
  double regularisation = 0.05;  // added to the covariance diagonal, times its mean variance
  // Sample and search in a frame rotated so that the face is upright (eye corners level): the
  // descriptors then do not have to cover head roll.
  bool upright = true;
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
  // kNormal: the full inverse covariance; kPatch, kHog: a single column of inverse variances.
  Eigen::MatrixXd inverse_cov;
  double mahalanobis(const Eigen::VectorXd& g) const;
};

// What a 2D descriptor reads at one pyramid level: the gradients (kPatch), or, for kHog, the
// histogram of every cell-sized square already summed: cells(y, x) holds the kHogBins sums over
// the square whose top-left pixel is (x, y), interleaved, so that a descriptor is 16 reads of 8
// contiguous floats.
struct FeatureImage {
  ProfileKind kind = ProfileKind::kPatch;
  cv::Mat gx, gy;  // CV_32F gradients
  cv::Mat cells;   // kHog: h x (w * kHogBins) CV_32F
  int cell = 0;    // kHog: cell side, px
};
constexpr int kHogBins = 8;
constexpr int kHogCells = 4;  // cells per side
// The cell side of kHog descriptors with half size k.
inline int hog_cell_size(int k) { return k / 2 > 1 ? k / 2 : 1; }

// `k` is the descriptor half size (it sets kHog's cell size).
FeatureImage feature_image(ProfileKind kind, const cv::Mat& level_image, int k);

// The descriptor of `f.kind` with half size k centred on pixel (cx, cy), descriptor_length()
// values into `out`. Pixels outside the image repeat the border (kPatch) or count as empty (kHog).
void describe(const FeatureImage& f, int cx, int cy, int k, double* out);
void describe(const FeatureImage& f, int cx, int cy, int k, float* out);  // the search's, faster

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
