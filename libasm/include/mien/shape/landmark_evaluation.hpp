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

struct EvaluationOptions {
  NmeNormalisation norm = NmeNormalisation::kOuterCorners;
  // The points the overall NME is over: "" for all, else a subset of the scheme ("51", "49").
  std::string subset;
  std::vector<double> thresholds = kDefaultThresholds;  // failure rates and CED areas
};

struct FaceError {
  std::string stem;
  double nme = kMissing;                  // over the evaluated points
  std::map<std::string, double> regions;  // per scheme region
  std::vector<double> points;             // each point's error over the reference distance
  std::string note;                       // why the prediction is missing
};

struct LandmarkEvaluation {
  std::vector<FaceError> faces;      // every image with true landmarks
  std::vector<std::string> skipped;  // unreadable truth files, with the reason
  std::vector<double> errors;        // faces[i].nme
  std::vector<int> evaluated;        // the points the overall NME is over
  ErrorSummary overall;
  std::map<std::string, ErrorSummary> regions;
  std::vector<ErrorSummary> points;  // per landmark, over every face (missing ones included)
};

// The points of `subset` in `scheme` ("" or "all": every point). Throws InvalidArgument naming
// the subsets the scheme has.
std::vector<int> evaluated_points(const Scheme& scheme, const std::string& subset);

// Reads `<pred_dir>/<stem>.pts` for every entry with true landmarks, from whichever of
// `pred_dirs` holds it (the folders of a sharded run: together they are one run's). Throws
// IoError when one is not a folder or two hold a prediction of one stem; `faces` is empty when
// no entry has true landmarks.
LandmarkEvaluation evaluate_predictions(const std::vector<ListEntry>& truth,
                                        const std::vector<std::string>& pred_dirs,
                                        const Scheme& scheme, const EvaluationOptions& options);
LandmarkEvaluation evaluate_predictions(const std::vector<ListEntry>& truth,
                                        const std::vector<std::string>& pred_dirs,
                                        const Scheme& scheme, NmeNormalisation norm);
LandmarkEvaluation evaluate_predictions(const std::vector<ListEntry>& truth,
                                        const std::string& pred_dir, const Scheme& scheme,
                                        NmeNormalisation norm);

// What the normalisation divides by, in words ("outer eye corners").
const char* normaliser_description(NmeNormalisation norm);

}  // namespace mien::shape
