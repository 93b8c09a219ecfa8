#include "mien/shape/landmark_evaluation.hpp"

#include <filesystem>
#include <opencv2/core.hpp>

#include "mien/core/error.hpp"

namespace fs = std::filesystem;

namespace mien::shape {
namespace {

// The one prediction of `stem` among `dirs` ("" when none has one). Two are an error of the
// whole evaluation, not a missing face: throws IoError naming both.
std::string prediction_path(const std::string& stem, const std::vector<std::string>& dirs) {
  std::string found;
  for (const auto& d : dirs) {
    const std::string p = d + "/" + stem + ".pts";
    if (!fs::exists(p)) continue;
    if (!found.empty())
      throw IoError(p + ": a second prediction of " + stem + " (also " + found + ")");
    found = p;
  }
  return found;
}

FaceError face_error(const std::string& stem, const Shape& truth,
                     const std::vector<std::string>& pred_dirs, const Scheme& scheme,
                     NmeNormalisation norm, const std::vector<int>& evaluated) {
  FaceError r;
  r.stem = stem;
  const std::string p = prediction_path(stem, pred_dirs);
  try {
    if (p.empty()) throw IoError(pred_dirs.front() + "/" + stem + ".pts: no prediction");
    const Shape s = read_pts(p, scheme.n_points);
    r.nme = nme(s, truth, scheme, norm, evaluated);
    for (const auto& [name, idx] : scheme.regions)
      r.regions[name] = nme(s, truth, scheme, norm, idx);
    const double d = reference_distance(truth, scheme, norm);
    for (int i = 0; i < scheme.n_points; ++i)
      r.points.push_back(cv::norm(s.point(i) - truth.point(i)) / d);
  } catch (const std::exception& ex) {
    r.note = ex.what();
    r.nme = kMissing;
    for (const auto& [name, idx] : scheme.regions) r.regions[name] = kMissing;
    r.points.assign(scheme.n_points, kMissing);
  }
  return r;
}

}  // namespace

std::vector<int> evaluated_points(const Scheme& scheme, const std::string& subset) {
  if (subset.empty() || subset == "all") {
    std::vector<int> all(scheme.n_points);
    for (int i = 0; i < scheme.n_points; ++i) all[i] = i;
    return all;
  }
  const auto it = scheme.subsets.find(subset);
  if (it != scheme.subsets.end()) return it->second;
  std::string names = "all";
  for (const auto& [k, v] : scheme.subsets) names += ", " + k;
  throw InvalidArgument("scheme " + scheme.name + " has no point subset '" + subset +
                        "' (it has: " + names + ")");
}

LandmarkEvaluation evaluate_predictions(const std::vector<ListEntry>& truth,
                                        const std::string& pred_dir, const Scheme& scheme,
                                        NmeNormalisation norm) {
  return evaluate_predictions(truth, std::vector<std::string>{pred_dir}, scheme, norm);
}

LandmarkEvaluation evaluate_predictions(const std::vector<ListEntry>& truth,
                                        const std::vector<std::string>& pred_dirs,
                                        const Scheme& scheme, NmeNormalisation norm) {
  EvaluationOptions options;
  options.norm = norm;
  return evaluate_predictions(truth, pred_dirs, scheme, options);
}

LandmarkEvaluation evaluate_predictions(const std::vector<ListEntry>& truth,
                                        const std::vector<std::string>& pred_dirs,
                                        const Scheme& scheme, const EvaluationOptions& options) {
  if (pred_dirs.empty()) throw InvalidArgument("evaluate_predictions: no predictions folder");
  for (const auto& d : pred_dirs)
    if (!fs::is_directory(d)) throw IoError(d + ": predictions folder does not exist");
  LandmarkEvaluation ev;
  ev.evaluated = evaluated_points(scheme, options.subset);
  check_thresholds(options.thresholds);  // refused before any reading
  for (const auto& e : truth) {
    std::optional<Shape> t;
    try {
      t = load_landmarks(e, scheme.n_points);
    } catch (const std::exception& ex) {
      ev.skipped.push_back(ex.what());
      continue;
    }
    if (!t) continue;  // an image without truth is not part of the evaluation
    ev.faces.push_back(
        face_error(entry_name(e), *t, pred_dirs, scheme, options.norm, ev.evaluated));
  }
  if (ev.faces.empty()) return ev;
  std::map<std::string, std::vector<double>> region_errors;
  for (const auto& f : ev.faces) {
    ev.errors.push_back(f.nme);
    for (const auto& [k, v] : f.regions) region_errors[k].push_back(v);
  }
  ev.overall = summarise_errors(ev.errors, options.thresholds);
  for (const auto& [k, v] : region_errors) ev.regions[k] = summarise_errors(v, options.thresholds);
  for (int i = 0; i < scheme.n_points; ++i) {
    std::vector<double> e;
    for (const auto& f : ev.faces) e.push_back(f.points[i]);
    ev.points.push_back(summarise_errors(e, options.thresholds));
  }
  return ev;
}

const char* normaliser_description(NmeNormalisation norm) {
  switch (norm) {
    case NmeNormalisation::kOuterCorners:
      return "outer eye corners";
    case NmeNormalisation::kPupils:
      return "eye centres";
    case NmeNormalisation::kBoxDiagonal:
      return "box diagonal";
    case NmeNormalisation::kBoxArea:
      return "square root of the box area";
  }
  return "?";
}

}  // namespace mien::shape
