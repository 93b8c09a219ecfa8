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

// The estimate's frame (upright, the face's RMS radius face_rms_px) and its features with
// grid x grid cells of `cell` pixels around each point.
StageInput stage_input(const AsmModel& model, double face_rms_px, const cv::Mat& gray,
                       const Shape& estimate, int cell, int grid);

// The estimate moved by basis * coefficients in its working frame, back in the image, projected
// onto the shape model within its three-sigma bounds.
Shape apply_update(const AsmModel& model, const Eigen::MatrixXf& basis, const StageInput& in,
                   const Eigen::VectorXf& coefficients);

// The basis of the updates: translation, scale and rotation of the mean shape and the modes,
// orthonormalised.
Eigen::MatrixXf update_basis(const ShapeModel& sm);

}  // namespace mien::shape::detail
