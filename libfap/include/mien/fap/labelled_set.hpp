// Expression sets with their landmarks: each image's from its manifest or the .pts beside it,
// otherwise found with the ASM; what mien-fap-learn learns from and mien-eval warp evaluates.
// Thread-safety: pure functions; the fitting runs on `threads` workers with one detector each.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mien/core/parallel.hpp"
#include "mien/fap/expression_set.hpp"
#include "mien/fap/fap_learn.hpp"
#include "mien/fap/texture_learn.hpp"
#include "mien/shape/scheme.hpp"

namespace mien::fap {

struct LoadedSample {
  ExpressionSample sample;
  std::optional<shape::Shape> shape;
  std::string source;   // "pts", "fitted", or empty when skipped
  std::string skipped;  // why it was skipped
};

// Reads every set (each with `layout`), prefixes subjects with the set's number when several sets
// are given (so that subject names cannot collide), and finds each image's landmarks. The model is
// loaded only if some image needs fitting; its scheme must be `scheme` (else InvalidArgument).
// `pattern`: the name pattern of the kPattern layout (read_expression_set).
std::vector<LoadedSample> load_expression_sets(const std::vector<std::string>& sets,
                                               SetLayout layout, const shape::Scheme& scheme,
                                               const std::string& model_path, int threads,
                                               const ProgressFn& progress = nullptr,
                                               const std::string& pattern = "");

// The usable samples as the learner takes them.
std::vector<LabelledShape> labelled_shapes(const std::vector<LoadedSample>& samples);

// The usable samples' photos (read as 8-bit BGR; IoError naming an unreadable one) with their
// landmarks, for learning textures.
std::vector<TexturePhoto> texture_photos(const std::vector<LoadedSample>& samples, int threads);

// A digest of the samples (image names, subjects, expressions, landmark sources) for the table's
// provenance.
std::string samples_digest(const std::vector<LoadedSample>& samples);

}  // namespace mien::fap
