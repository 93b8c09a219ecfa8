// Landmark error metrics as the field reports them (300-W protocol; ANCHORS.md): NME over a
// reference distance, CED curves, AUC and failure rate.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "mien/core/enum_names.hpp"
#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::shape {

enum class NmeNormalisation {
  kOuterCorners,  // distance between the outer eye corners (300-W "inter-ocular")
  kPupils,        // distance between the eye centres ("inter-pupil")
  kBoxDiagonal,   // diagonal of the true points' bounding box
  kBoxArea,       // sqrt(width * height) of the true points' bounding box (Menpo challenge)
};
inline constexpr EnumNames<NmeNormalisation, 4> kNmeNormalisationNames{
    {{NmeNormalisation::kOuterCorners, "corners"},
     {NmeNormalisation::kPupils, "pupils"},
     {NmeNormalisation::kBoxDiagonal, "box"},
     {NmeNormalisation::kBoxArea, "box-area"}}};
MIEN_ENUM_FUNCTIONS(NmeNormalisation, kNmeNormalisationNames, nme_normalisation_from_string,
                    "normalisation")

double reference_distance(const Shape& truth, const Scheme& scheme, NmeNormalisation norm);

// Mean point-to-point error over `points` (all when empty) divided by the reference distance.
double nme(const Shape& pred, const Shape& truth, const Scheme& scheme, NmeNormalisation norm,
           const std::vector<int>& points = {});

constexpr double kMissing = std::numeric_limits<double>::infinity();

// The thresholds the field reports failure rates and CED areas at (300-W: 0.08; Menpo: 0.10).
inline const std::vector<double> kDefaultThresholds = {0.08, 0.10};

// The failure rate (share of faces above `threshold` or missing) and the area under the CED up
// to it, divided by it.
struct ThresholdSummary {
  double threshold = 0.0, failure_rate = 0.0, auc = 0.0;
};

// The statistics of menpofit's and 300-W's tables. The spread (mean, standard deviation, median,
// median absolute deviation, maximum) is over the faces that have a prediction (kMissing when
// none has); the failure rates and the areas under the CED count a missing face as a failure
// (as an error above every threshold).
struct ErrorSummary {
  int n = 0;        // faces
  int missing = 0;  // of them without a prediction
  double mean = 0.0, std = 0.0, median = 0.0, mad = 0.0, max = 0.0;
  std::vector<ThresholdSummary> at;  // one per threshold, in the order asked
  // The entry of `threshold`; throws InvalidArgument when it was not asked for.
  const ThresholdSummary& at_threshold(double threshold) const;
};
// `errors` holds one NME per face, kMissing for a face with no prediction. Throws
// InvalidArgument for a threshold that is not in (0, 1].
ErrorSummary summarise_errors(const std::vector<double>& errors,
                              const std::vector<double>& thresholds = kDefaultThresholds);

// Throws InvalidArgument naming the first threshold that is not in (0, 1].
void check_thresholds(const std::vector<double>& thresholds);

// Parses a comma-separated threshold list ("0.08,0.1"); throws InvalidArgument naming the bad
// item (not a number, or not in (0, 1]), or for an empty one.
std::vector<double> parse_thresholds(const std::string& list);

// Share of faces with error <= each threshold.
std::vector<double> ced_curve(const std::vector<double>& errors,
                              const std::vector<double>& thresholds);
// Area under the CED from 0 to `limit`, divided by `limit`.
double ced_auc(const std::vector<double>& errors, double limit);

}  // namespace mien::shape
