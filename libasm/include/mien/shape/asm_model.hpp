// The trained Active Shape Model and its file (docs/formats.md, `format: mien.asm_model`).
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <string>

#include "mien/core/provenance.hpp"
#include "mien/shape/cascade.hpp"
#include "mien/shape/detector.hpp"
#include "mien/shape/profile.hpp"
#include "mien/shape/scheme.hpp"
#include "mien/shape/shape_model.hpp"

namespace mien::shape {

constexpr int kAsmModelFormatVersion = 1;

// How a model was made: written into the file so that a model explains itself.
struct TrainingInfo {
  Provenance provenance;  // digest: of the training images' names and landmarks
  std::string options;    // the training options, as "key=value" pairs
  int n_images = 0;       // listed
  int n_used = 0;         // trained on (before mirroring)
  bool mirrored = false;
};

struct AsmModel {
  Scheme scheme;
  ShapeModel shape_model;
  ProfileModel profiles;
  DetectorConfig detector;
  BoxMapping detector_box;  // box from `detector` -> initial shape
  BoxMapping fallback_box;  // box from detector.fallback_cascade -> initial shape (may be empty)
  BoxMapping points_box;    // bounding box of the true points -> initial shape
  Cascade cascade;          // empty: the profile search alone (files without a `cascade` key)
  TrainingInfo info;

  int n_points() const { return scheme.n_points; }
  const BoxMapping& mapping(BoxSource source) const {
    return source == BoxSource::kDetector ? detector_box : points_box;
  }
};

// Atomic: an interrupted save leaves no partial file. Throws IoError.
void save_model(const std::string& path, const AsmModel& model);
// Throws IoError for a missing or unreadable file, FormatError (naming the file and the key) for a
// foreign format, a newer format_version, a missing key or a matrix of the wrong size.
AsmModel load_model(const std::string& path);

}  // namespace mien::shape
