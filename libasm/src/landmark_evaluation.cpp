#include "mien/shape/landmark_evaluation.hpp"

#include <filesystem>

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
                     NmeNormalisation norm) {
  FaceError r;
  r.stem = stem;
  const std::string p = prediction_path(stem, pred_dirs);
  try {
    if (p.empty()) throw IoError(pred_dirs.front() + "/" + stem + ".pts: no prediction");
    const Shape s = read_pts(p, scheme.n_points);
    r.nme = nme(s, truth, scheme, norm);
    for (const auto& [name, idx] : scheme.regions)
      r.regions[name] = nme(s, truth, scheme, norm, idx);
  } catch (const std::exception& ex) {
    r.note = ex.what();
    for (const auto& [name, idx] : scheme.regions) r.regions[name] = kMissing;
  }
  return r;
}

}  // namespace

LandmarkEvaluation evaluate_predictions(const std::vector<ListEntry>& truth,
                                        const std::string& pred_dir, const Scheme& scheme,
                                        NmeNormalisation norm) {
  return evaluate_predictions(truth, std::vector<std::string>{pred_dir}, scheme, norm);
}

LandmarkEvaluation evaluate_predictions(const std::vector<ListEntry>& truth,
                                        const std::vector<std::string>& pred_dirs,
                                        const Scheme& scheme, NmeNormalisation norm) {
  if (pred_dirs.empty()) throw InvalidArgument("evaluate_predictions: no predictions folder");
  for (const auto& d : pred_dirs)
    if (!fs::is_directory(d)) throw IoError(d + ": predictions folder does not exist");
  LandmarkEvaluation ev;
  for (const auto& e : truth) {
    std::optional<Shape> t;
    try {
      t = load_landmarks(e, scheme.n_points);
    } catch (const std::exception& ex) {
      ev.skipped.push_back(ex.what());
      continue;
    }
    if (!t) continue;  // an image without truth is not part of the evaluation
    ev.faces.push_back(face_error(entry_name(e), *t, pred_dirs, scheme, norm));
  }
  if (ev.faces.empty()) return ev;
  std::map<std::string, std::vector<double>> region_errors;
  for (const auto& f : ev.faces) {
    ev.errors.push_back(f.nme);
    for (const auto& [k, v] : f.regions) region_errors[k].push_back(v);
  }
  ev.overall = summarise_errors(ev.errors);
  for (const auto& [k, v] : region_errors) ev.regions[k] = summarise_errors(v);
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
  }
  return "?";
}

}  // namespace mien::shape
