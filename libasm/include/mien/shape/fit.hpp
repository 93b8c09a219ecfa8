// Fitting the ASM to an image (section 2.1 of the paper, "matching"): detector box -> initial
// shape -> multi-resolution profile search -> bounded shape fit -> convergence test.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include "mien/core/enum_names.hpp"
#include "mien/shape/asm_model.hpp"
#include "mien/shape/working_frame.hpp"

namespace mien::shape {

enum class ShapeFitMethod {
  kRobust,   // Ceres: bounded b, Huber loss on each point's residual
  kClassic,  // Cootes et al. 1995 closed-form alignment and projection, b clamped
};
inline constexpr EnumNames<ShapeFitMethod, 2> kShapeFitMethodNames{
    {{ShapeFitMethod::kRobust, "robust"}, {ShapeFitMethod::kClassic, "classic"}}};
MIEN_ENUM_FUNCTIONS(ShapeFitMethod, kShapeFitMethodNames, shape_fit_method_from_string,
                    "shape fit method")

enum class FitStatus { kConverged, kMaxIterations };
inline constexpr EnumNames<FitStatus, 2> kFitStatusNames{
    {{FitStatus::kConverged, "converged"}, {FitStatus::kMaxIterations, "max_iterations"}}};
MIEN_ENUM_FUNCTIONS(FitStatus, kFitStatusNames, fit_status_from_string, "fit status")

// Which search finds the points from the start shape.
enum class SearchMethod {
  // kCascade when the model has a cascade (on held-out HELEN the profile search after it
  // loses accuracy: models/README.md), else kProfile
  kAuto,
  kProfile,  // the paper's multi-resolution profile search
  kCascade,  // the model's supervised descent cascade (cascade.hpp) alone
  kBoth,     // the cascade, then the profile search from its result
};
inline constexpr EnumNames<SearchMethod, 4> kSearchMethodNames{{{SearchMethod::kAuto, "auto"},
                                                                {SearchMethod::kProfile, "profile"},
                                                                {SearchMethod::kCascade, "cascade"},
                                                                {SearchMethod::kBoth, "both"}}};
MIEN_ENUM_FUNCTIONS(SearchMethod, kSearchMethodNames, search_method_from_string, "search method")

struct FitOptions {
  SearchMethod search = SearchMethod::kAuto;
  int max_iterations = 10;    // per pyramid level
  double tolerance_px = 0.3;  // converged when the mean point move falls below this (level px)
  BoundRule bound = BoundRule::kThreeSigma;
  double k_sigma = 3.0;  // for kThreeSigma
  ShapeFitMethod method = ShapeFitMethod::kRobust;
  double huber_px = 2.0;  // Huber scale of the robust fit, in level pixels
  // Robust fit: weight of the Gaussian shape prior, as the point noise (level px) at which it
  // weighs as much as the image; 0: bounds only (the paper's constraint; docs/design-notes.md).
  double prior_px = 5.0;
  int search_half_length = 0;  // 0: the model's
  int levels = 0;              // 0: all of the model's levels
  // Cascade: also run it on the mirror image from the mirrored start and average the two
  // estimates, each point with its mirror partner (test-time flipping; twice the cascade's time).
  bool mirror_average = false;
  // Cascade: run it again this many times after the first, each time from the model's mean
  // shape placed at the last result's pose (its least-squares similarity): the stages start as
  // in training, from a mean face, but nearer the face than the box put it
  // (docs/design-notes.md, "Restarts"). 0: the cascade once.
  int cascade_restarts = 2;
  // Besides `start`, fit from it scaled by each factor about its centroid and keep the fit whose
  // points look most like the training faces' (the lowest profile_cost): a detector box that
  // holds only part of the face (or more than it) otherwise leaves the fit at the wrong size.
  // Each factor in [0.25, 4]; empty: the start alone.
  std::vector<double> start_scales;
  // With start_scales: try them only where the first fit's profile cost is above this (0: always),
  // so that a face the first start fits well costs one fit.
  double start_scales_above = 0.0;
  // A start box far too small (a detection of part of the face: a nose and mouth under a hat's
  // brim) leaves a small face-shaped fit inside the face, which costs more than a good fit.
  // Where a located fit's profile cost is above rescue_above (0: never), the landmarker
  // (locate_landmarks from a detection, on the fit it keeps after the box choice and the second
  // opinions; locate_every_face, each face; locate_in_box; not fit() alone, nor the fit from an
  // annotation's box, which measures the search alone) fits again from the
  // start scaled by each of rescue_scales and keeps such a fit only where its cost is below the
  // first's by rescue_gain of it (a fit that merely grows over the same face costs a few percent
  // less) and its centre lies within the start box grown to twice its size (not another face's;
  // docs/design-notes.md, "Finding the face").
  std::vector<double> rescue_scales = {1.6, 2.0, 2.5, 3.0};
  double rescue_above = 1.2;
  double rescue_gain = 0.1;
  void validate() const;
};

struct FitResult {
  Shape shape;  // image coordinates
  FitStatus status = FitStatus::kMaxIterations;
  int iterations = 0;                 // over all levels
  double mean_move_px = 0.0;          // last iteration's mean point move, image pixels
  Eigen::VectorXd b;                  // shape parameters
  std::vector<int> level_iterations;  // coarsest first
  // The cascade's estimate before its local stages (a shape of the model; empty without local
  // stages): what profile costs judge, so that the local stages' pull of points onto edges
  // cannot make a fit off the face look like one (judged_shape()).
  Shape before_local;
  // profile_cost of judged_shape() where the fit computed it (with start_scales), else NaN.
  double profile_cost = std::numeric_limits<double>::quiet_NaN();
  // The cascade's: the photo reduced for its last stages (empty for the profile search), which
  // profile_cost may sample instead of reducing the photo again.
  FrameSource source;
  const Shape& judged_shape() const { return before_local.size() > 0 ? before_local : shape; }
};

// Searches from `start` (image coordinates). `gray` is an 8-bit grey image.
FitResult fit(const AsmModel& model, const cv::Mat& gray, const Shape& start,
              const FitOptions& options = {});

// How unlike its training faces the image is at the shape's points: the median over points of the
// finest level's profile Mahalanobis distance, per descriptor value (lower: a better fit). It
// tells two fits of one face apart (a start turned the wrong way, a box on part of the face).
double profile_cost(const AsmModel& model, const cv::Mat& gray, const Shape& shape);
// The same sampled from `source` where it holds the cost's frame (a fit's FitResult::source), else
// from the photo: no second reduction of the photo (on HELEN photos the cost 0.88 -> 0.50 ms on
// one core), at a cost 0.5% from the photo's on average (3.5% at most; the source was smoothed
// for the fit's start, not its result).
double profile_cost(const AsmModel& model, const cv::Mat& gray, const Shape& shape,
                    const FrameSource& source);
// A fit's cost: of its judged_shape(), sampled from its source. Every choice between fits (start
// sizes, second opinions, the rescue, the rejection of boxes) compares these.
double profile_cost(const AsmModel& model, const cv::Mat& gray, const FitResult& fit);

// The initial shape for a box of the given convention.
Shape initial_shape(const AsmModel& model, const FaceBox& box, BoxSource source);

// The constrained fit alone (exposed for tests): pose and b with pose(mean + P b) ~ target, b
// bounded by `limits`, starting from (pose, b).
// prior_px > 0 adds the Gaussian shape prior sum_j (prior_px b_j)^2 / lambda_j (a MAP fit).
void fit_shape_robust(const ShapeModel& model, const Shape& target, const Eigen::VectorXd& limits,
                      double huber_scale, Similarity& pose, Eigen::VectorXd& b,
                      int max_iterations = 20, double prior_px = 0.0);

}  // namespace mien::shape
