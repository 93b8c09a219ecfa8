// What training and fitting share of one cascade stage: the estimate's working frame and
// features, and the update taken back to the image and onto the shape model.
#pragma once

#include "mien/shape/asm_model.hpp"
#include "mien/shape/cascade.hpp"
#include "mien/shape/working_frame.hpp"

namespace mien::shape::detail {

struct StageInput {
  Similarity to_frame;       // image -> working coordinates
  Shape working;             // the estimate in the working frame
  Eigen::VectorXf features;  // cascade_features, then 1 (the bias)
};

// The photo smoothed and reduced once for a cascade run from `start` (the scale of the start's
// frame, the start's box grown by 0.35 of its side on every side): the run's stages and its
// restarts sample it rather than reduce the photo again for each estimate (on 0.3-1 MP HELEN
// photos a fit with two restarts 8.2 -> 4.25 ms on one core), until an estimate's frame leaves
// it or its scale drifts from the source's by more than a quarter (`holds`; of the 1530 stage
// frames of the 128 fits of the 87 held-out HELEN faces, 35 made it again, 2026-12-22).
FrameSource run_source(const AsmModel& model, double face_rms_px, const cv::Mat& gray,
                       const Shape& start);

// The estimate's frame (upright, the face's RMS radius face_rms_px) and its features with
// grid x grid cells of `cell` pixels around each point, sampled from `source`. Where the source
// is empty, lacks some of the frame's pixels or was reduced for a scale more than a quarter off
// the frame's (the estimate has moved or grown away from the run's start), it is first made again
// for the estimate (run_source) and `remade` (if given) says so: the later stages and restarts
// sample the new one.
StageInput stage_input(const AsmModel& model, double face_rms_px, const cv::Mat& gray,
                       const Shape& estimate, int cell, int grid, FrameSource& source,
                       bool* remade = nullptr);

// The estimate moved by basis * coefficients in its working frame, back in the image, projected
// onto the shape model within its three-sigma bounds.
Shape apply_update(const AsmModel& model, const Eigen::MatrixXf& basis, const StageInput& in,
                   const Eigen::VectorXf& coefficients);

// What a local stage reads for point p of n: the features of points p - reach .. p + reach
// (clamped to 0 .. n - 1), then 1 (the bias).
void local_features(const Eigen::VectorXf& all, int p, int n, int per_point, int reach,
                    Eigen::VectorXf& out);

// A local stage's move of every point (working frame, x0 y0 x1 y1 ...) from the features around
// it, each at most kLocalMoveLimit times face_rms_px long.
Eigen::VectorXf local_move(const CascadeStage& stage, const StageInput& in, double face_rms_px);

// The estimate moved by `stage` in its working frame, back in the image: a global stage's move
// (in `basis`) projected onto the shape model (apply_update), a local stage's as it is.
Shape apply_stage(const AsmModel& model, const Eigen::MatrixXf& basis, const CascadeStage& stage,
                  const StageInput& in, double face_rms_px);

// The basis of the updates: translation, scale and rotation of the mean shape and the modes,
// orthonormalised.
Eigen::MatrixXf update_basis(const ShapeModel& sm);

}  // namespace mien::shape::detail
