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
// frame, the start's box grown by 0.35 of its side on every side: of the 1164 stage frames of
// the 87 held-out HELEN faces 3 reach beyond it, 186 with a fifth; kept for the restarts too, 30
// of 1176): the run's stages sample it rather than reduce the photo again for each estimate (on
// 0.3-1 MP HELEN photos a fit with two restarts 8.2 -> 5.4 ms on one core, 4.25 ms with the
// restarts' source kept).
FrameSource run_source(const AsmModel& model, double face_rms_px, const cv::Mat& gray,
                       const Shape& start);

// The estimate's frame (upright, the face's RMS radius face_rms_px) and its features with
// grid x grid cells of `cell` pixels around each point, sampled from `source` where it holds the
// frame's pixels (else from the frame's own source).
StageInput stage_input(const AsmModel& model, double face_rms_px, const cv::Mat& gray,
                       const Shape& estimate, int cell, int grid, const FrameSource& source);

// The estimate moved by basis * coefficients in its working frame, back in the image, projected
// onto the shape model within its three-sigma bounds.
Shape apply_update(const AsmModel& model, const Eigen::MatrixXf& basis, const StageInput& in,
                   const Eigen::VectorXf& coefficients);

// The basis of the updates: translation, scale and rotation of the mean shape and the modes,
// orthonormalised.
Eigen::MatrixXf update_basis(const ShapeModel& sm);

}  // namespace mien::shape::detail
