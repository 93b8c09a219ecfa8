// An expression set with its landmarks: from each image's .pts where there is one, otherwise
// fitted with the ASM (shared by mien-fap-learn and mien-eval warp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "mien/fap/expression_set.hpp"
#include "mien/fap/fap_learn.hpp"
#include "mien/fap/fap_table.hpp"
#include "mien/shape/scheme.hpp"

namespace mien::cli {

struct LoadedSample {
  fap::ExpressionSample sample;
  std::optional<shape::Shape> shape;
  std::string source;   // "pts FILE", "fitted", or empty when skipped
  std::string skipped;  // why it was skipped
};

// Reads every set (each with `layout`), prefixes subjects with the set's index when several sets
// are given (so that subject names cannot collide), and finds each image's landmarks. The model is
// loaded only if some image needs fitting; its scheme must be `scheme`.
std::vector<LoadedSample> load_expression_sets(const std::vector<std::string>& sets,
                                               fap::SetLayout layout, const shape::Scheme& scheme,
                                               const std::string& model_path, int threads,
                                               Progress& progress);

// The usable samples as the learner takes them.
std::vector<fap::LabelledShape> labelled_shapes(const std::vector<LoadedSample>& samples);

// A digest of the samples (images, subjects, expressions, landmark sources) for the table file.
std::string samples_digest(const std::vector<LoadedSample>& samples);

// Point lists as the paper prints them: runs as ranges ("48-67", "21, 22").
std::string format_points(const std::vector<int>& points);

}  // namespace mien::cli
