// Evaluating a folder of predicted landmarks against the truth (300-W protocol: a face without a
// prediction counts as a failure; metrics.hpp says how each statistic treats it).
// Thread-safety: pure functions.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "mien/shape/landmark_io.hpp"
#include "mien/shape/metrics.hpp"

namespace mien::shape {

struct FaceError {
  std::string stem;
  double nme = kMissing;
  std::map<std::string, double> regions;  // per scheme region
  std::string note;                       // why the prediction is missing
};

struct LandmarkEvaluation {
  std::vector<FaceError> faces;      // every image with true landmarks
  std::vector<std::string> skipped;  // unreadable truth files, with the reason
  std::vector<double> errors;        // faces[i].nme
  ErrorSummary overall;
  std::map<std::string, ErrorSummary> regions;
};

// Reads `<pred_dir>/<stem>.pts` for every entry with true landmarks, from whichever of
// `pred_dirs` holds it (the folders of a sharded run: together they are one run's). Throws
// IoError when one is not a folder or two hold a prediction of one stem; `faces` is empty when
// no entry has true landmarks.
LandmarkEvaluation evaluate_predictions(const std::vector<ListEntry>& truth,
                                        const std::vector<std::string>& pred_dirs,
                                        const Scheme& scheme, NmeNormalisation norm);
LandmarkEvaluation evaluate_predictions(const std::vector<ListEntry>& truth,
                                        const std::string& pred_dir, const Scheme& scheme,
                                        NmeNormalisation norm);

// What the normalisation divides by, in words ("outer eye corners").
const char* normaliser_description(NmeNormalisation norm);

}  // namespace mien::shape
