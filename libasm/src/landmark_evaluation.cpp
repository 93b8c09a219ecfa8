#include "mien/shape/landmark_evaluation.hpp"

#include <filesystem>

#include "mien/core/error.hpp"

namespace fs = std::filesystem;

namespace mien::shape {
namespace {

FaceError face_error(const std::string& stem, const Shape& truth, const std::string& pred_dir,
                     const Scheme& scheme, NmeNormalisation norm) {
  FaceError r;
  r.stem = stem;
  const std::string p = pred_dir + "/" + stem + ".pts";
  try {
    if (!fs::exists(p)) throw IoError(p + ": no prediction");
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
  if (!fs::is_directory(pred_dir)) throw IoError(pred_dir + ": predictions folder does not exist");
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
    ev.faces.push_back(face_error(file_stem(e.image), *t, pred_dir, scheme, norm));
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
