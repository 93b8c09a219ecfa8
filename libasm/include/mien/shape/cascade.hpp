// A cascade of supervised descent stages (Xiong and De la Torre, CVPR 2013, "Supervised Descent
// Method and its Applications to Face Alignment"): each stage maps HOG features sampled at the
// current points to an update of the points, by a linear map learned with ridge regression from
// many perturbed starts. Every stage works in the working frame of the current estimate (upright,
// the face at the model's size, working_frame.hpp); its update lies in the span of the shape
// model (pose and modes) and the result is projected onto the model within its bounds, so that
// every estimate stays a plausible face. Thread-safety: pure functions and value types.
#pragma once

#include <vector>

#include "mien/core/parallel.hpp"
#include "mien/shape/descriptor.hpp"
#include "mien/shape/landmark_io.hpp"
#include "mien/shape/shape_model.hpp"
#include "mien/shape/working_frame.hpp"

namespace mien::shape {

struct AsmModel;

struct CascadeOptions {
  int stages = 0;  // 0: no cascade
  // The working frame's face size (RMS radius, px) the stages read their features in.
  double face_rms_px = 80.0;
  // HOG cell size (working pixels) of each stage, coarse to fine; the last repeats.
  std::vector<int> cell_px = {16, 12, 8, 8, 6, 6};
  // Cells per side of each stage's grid around a point (2: 2 x 2 cells, 32 features a point;
  // 4: SIFT's 4 x 4, 128); the last repeats.
  std::vector<int> grid = {2};
  int starts = 10;              // perturbed starts per training image (and per mirrored copy)
  double jitter_shift = 0.05;   // start translation sigma, times the face's box width
  double jitter_scale = 0.06;   // start log-scale sigma
  double jitter_roll = 0.06;    // start rotation sigma, radians
  double regularisation = 0.3;  // ridge weight, times the mean feature variance
  // Training faces seen through random affine warps beyond similarity (which the working frame
  // takes out): `affine_copies` more copies of every face (and mirrored copy), each stretched by
  // exp(N(0, affine_jitter)) along x and along y and sheared by N(0, affine_jitter), about the
  // face's centre; 0: none.
  int affine_copies = 0;
  double affine_jitter = 0.08;
  // The last `local_stages` of the stages move each point by the features around it alone (one
  // map per point, from its own cells and those of the `local_reach` points before and after it
  // in the scheme's order, to its two coordinates) instead of one map from every point's
  // features to the whole shape. Their moves are not projected onto the shape model: they refine
  // a model shape by at most kLocalMoveLimit face radii a point; 0: none.
  int local_stages = 0;
  int local_reach = 2;
  unsigned seed = 1;
  void validate() const;
  int cell(int stage) const { return cell_px[std::min<size_t>(stage, cell_px.size() - 1)]; }
  int grid_of(int stage) const { return grid[std::min<size_t>(stage, grid.size() - 1)]; }
};

// The largest move of a point in one local stage, times the face's RMS radius.
constexpr double kLocalMoveLimit = 0.1;

struct CascadeStage {
  int cell = 8;  // HOG cell size, working pixels
  int grid = 2;  // cells per side around each point
  // Global: (features + 1) x basis size, bias last. Local: (point features + 1) x 2n, point p's
  // map in columns 2p (x) and 2p + 1 (y).
  Eigen::MatrixXf map;
  bool local = false;
  int reach = 0;  // local: the points before and after each point whose cells it also reads
};

struct Cascade {
  CascadeOptions options;
  // 2n x q orthonormal columns (x0, y0, x1, y1, ...): the span of every update in the working
  // frame: translation, scale, rotation of the mean shape and the shape modes.
  Eigen::MatrixXf basis;
  std::vector<CascadeStage> stages;
  bool empty() const { return stages.empty(); }
};

// Features per point: grid x grid HOG cells of `cell` pixels centred on it (kHogBins
// orientations each), normalised as SIFT (unit length, clipped at 0.2, unit length again).
constexpr int kCascadeCells = 2;  // the grid of models that do not state one
constexpr int cascade_point_features(int grid) { return grid * grid * kHogBins; }
constexpr int kCascadePointFeatures = cascade_point_features(kCascadeCells);
// The features of `working` (working-frame points) on `f` (a kHog FeatureImage), in `out`: the
// reference frame_cascade_features is tested against.
void cascade_features(const FeatureImage& f, const Shape& working, Eigen::VectorXf& out,
                      int grid = kCascadeCells);
// The features straight from the working frame's pixels (CV_32F) with grid x grid cells of
// `cell` pixels, computing gradients and sums only where the points' cells lie: what training
// and fitting use. Equal to cascade_features on descriptor(kHog).prepare(frame, 2 * cell) with
// the same grid, up to the rounding of the cell sums to float.
void frame_cascade_features(const cv::Mat& frame, int cell, int grid, const Shape& working,
                            Eigen::VectorXf& out);
// The pixels of a frame of `size` that frame_cascade_features reads for these points and cells:
// each point's cells and the ring of one pixel around them that their gradients read. A frame
// rendered only there (render_working_frame) gives the same features as the whole frame.
std::vector<PixelSpan> cascade_cell_spans(const Shape& working, int cell, int grid, cv::Size size);

// The cascade of `model` run from `start` (image coordinates) on the 8-bit grey image. Its
// stages sample one source: the photo around the start smoothed and reduced for the start's
// scale (made once, where each stage's estimate would otherwise reduce the photo again; a stage
// whose frame reaches beyond it makes its own).
Shape run_cascade(const AsmModel& model, const cv::Mat& gray, const Shape& start);
// The same with a source kept between runs on the same photo: made here from `start` when
// empty, else reused (restarts near the first run's result; on 0.3-1 MP HELEN photos a fit with
// two restarts 5.4 -> 4.2 ms on one core).
// Without `local_stages` the run stops before the local stages (the restarts' runs before the
// last, whose results only place the next start).
Shape run_cascade(const AsmModel& model, const cv::Mat& gray, const Shape& start,
                  FrameSource& source, bool local_stages = true);
// The local stages alone, from `start` (a global stages' result).
Shape run_local_stages(const AsmModel& model, const cv::Mat& gray, const Shape& start,
                       FrameSource& source);

// Learns the cascade on the images of `entries` with landmarks (their flips too with `mirror`)
// from model's shape model, scheme and face size. Throws InvalidArgument when fewer than 2 images
// can be read.
Cascade train_cascade(const std::vector<ListEntry>& entries, const AsmModel& model,
                      const CascadeOptions& options, bool mirror, int threads,
                      const ProgressFn& progress = nullptr);

}  // namespace mien::shape
