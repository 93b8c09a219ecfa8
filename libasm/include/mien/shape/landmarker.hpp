// The whole landmarking step for one image: find the face's box (the detector's, or one made from
// known landmarks for evaluation), place the model's mean shape in it, fit the ASM.
// Thread-safety: as the FaceDetector passed in (one per thread).
#pragma once

#include <optional>
#include <string>

#include "mien/shape/detector.hpp"
#include "mien/shape/fit.hpp"

namespace mien::shape {

enum class StartBox {
  kLargestDetection,   // the largest face the detector finds (the tools' default)
  kMatchingDetection,  // evaluation (300-W protocol): the detection matching the truth, else the
                       // largest when there is no truth; a truth no detection matches fails
  kTruthBox,           // the truth's bounding box: the search alone, without the detector
};

struct LocateOptions {
  FitOptions fit;
  StartBox start = StartBox::kLargestDetection;
  // From the detector: where the fit of the chosen box has a profile cost above this (0: never),
  // the box may be a false detection (a nose and mouth taken for a face): the detector's later
  // passes (its fallback cascade, then turned) are searched too and the fit that costs less kept.
  // On by default since 2026-12-22 at 1.1, the cost's 83rd percentile on the HELEN validation
  // split, chosen there: with the shipped model's recipe it finds the 3 of 165 faces the first
  // cascade matched to nothing and takes the failures at 0.08 from 7.9% to 4.2%
  // (models/README.md). The cost's scale is that of HOG profile models; models with other
  // descriptors may want another threshold.
  double second_opinion_above = 1.1;
  // A fit with a profile cost above this (0: never) looks like no face: its box is a false
  // detection (clutter, an animal). From the largest detection, the next boxes are fitted in
  // turn and the first that looks like a face is kept (the cheapest fit where none does);
  // locate_every_face drops such faces. 1.65 since 2026-12-22 (seventh session): above every
  // fit of the HELEN validation split's 165 faces (largest 1.64, 99th percentile 1.39), so no
  // true face of that split is taken for a false one (docs/design-notes.md, "Finding the face").
  double reject_above = 1.65;
};

struct LocateResult {
  std::optional<FitResult> fit;  // empty when no start box was found: `failure` says why
  std::string failure;
  FaceBox box;                  // the start box used
  int n_faces = 0;              // faces detected (0 with kTruthBox)
  bool second_opinion = false;  // the detector's later passes were searched (and their box kept
                                // when `box` came from them: box.from_fallback or a roll)
  double rescue_scale = 0.0;    // the start's scale whose fit was kept (FitOptions::rescue_*),
                                // 0 when none was
  int rejected = 0;             // larger boxes passed over as no face (reject_above)
  double detect_ms = 0, fit_ms = 0;
};

// `gray`: 8-bit single channel. `detector` must use the model's detector settings (it is passed
// in so that a batch reuses one per thread). `truth`: the annotated landmarks, needed by
// kTruthBox and used by kMatchingDetection.
LocateResult locate_landmarks(const AsmModel& model, FaceDetector& detector, const cv::Mat& gray,
                              const LocateOptions& options = {},
                              const std::optional<Shape>& truth = std::nullopt);

// Every face the detector finds, each fitted from its own box (largest first), less those whose
// fit looks like no face (options.reject_above; empty when none is left; `rejected`, if given,
// counts those). options.start and options.second_opinion_above do not apply.
std::vector<LocateResult> locate_every_face(const AsmModel& model, FaceDetector& detector,
                                            const cv::Mat& gray, const LocateOptions& options = {},
                                            int* rejected = nullptr);

// The fit from a box the caller brings (a user's detector), in the convention of `source`: the
// model's detector's boxes (kDetector) or tight boxes around the landmarks (kPoints, the 300-W
// ground-truth boxes).
LocateResult locate_in_box(const AsmModel& model, const cv::Mat& gray, const FaceBox& box,
                           BoxSource source, const FitOptions& options = {});

}  // namespace mien::shape
