// The whole landmarking step for one image: detect the faces, take the largest, fit the ASM.
#pragma once

#include <optional>
#include <string>

#include "mien/shape/detector.hpp"
#include "mien/shape/fit.hpp"

namespace mien::shape {

struct LocateResult {
  std::optional<FitResult> fit;  // empty when no face was found
  cv::Rect2d box;                // the detection used
  int n_faces = 0;               // faces detected
};

// `gray`: 8-bit single channel. `detector` must use the model's detector settings (it is passed
// in so that a batch reuses one per thread).
LocateResult locate_landmarks(const AsmModel& model, const FaceDetector& detector,
                              const cv::Mat& gray, const FitOptions& options = {});

}  // namespace mien::shape
