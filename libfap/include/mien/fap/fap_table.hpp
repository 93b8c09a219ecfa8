// FAP tables (section 2.2.2 of the paper): per expression, the displacement T of every landmark
// from neutral in FAPU of the neutral face (eq 6-7). Learning is in fap_learn.hpp, eq 8 (applying
// a table with mu) in mu.hpp, the file in fap_table_io.hpp. Thread-safety: plain data.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mien/core/enum_names.hpp"
#include "mien/core/provenance.hpp"
#include "mien/fap/fapu.hpp"
#include "mien/fap/texture.hpp"
#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::fap {

enum class LearnRule {
  kMeanShape,  // the paper's: mean aligned expression shape minus mean aligned neutral shape
               // (of the subjects that show the expression, fap_learn.cpp)
  kPaired,     // each subject's own neutral -> expression displacement, averaged over subjects
};
inline constexpr EnumNames<LearnRule, 3> kLearnRuleNames{{{LearnRule::kMeanShape, "mean-shape"},
                                                          {LearnRule::kPaired, "paired"},
                                                          {LearnRule::kMeanShape, "paper"}}};
MIEN_ENUM_FUNCTIONS(LearnRule, kLearnRuleNames, learn_rule_from_string, "learning rule")

struct ExpressionTable {
  std::string name;  // normalised (expression_set.hpp)
  int n_subjects = 0, n_images = 0;
  // Per landmark: T(x), T(y) (eq 7) and their standard deviation over subjects, in the units of
  // FapTable::units; 0 where a point does not move along an axis.
  Eigen::VectorXd tx, ty, spread_x, spread_y;
};

struct FapTable {
  shape::Scheme scheme;
  LearnRule rule = LearnRule::kMeanShape;
  FapuMode fapu_mode = FapuMode::kPaper;
  PointUnits units;
  shape::Shape reference;  // the mean aligned neutral shape, canonical frame (face_frame.hpp)
  int n_neutral_images = 0, n_neutral_subjects = 0;
  std::vector<ExpressionTable> expressions;
  Provenance provenance;  // digest: of the labelled set (images, subjects, expressions, landmarks)
  TextureModel textures;  // learned from the set's photos (texture_learn.hpp); may be empty

  std::vector<std::string> expression_names() const;
  bool has(const std::string& expression) const;
  // Throws InvalidArgument naming the expressions the table has if `expression` is not one.
  const ExpressionTable& find(const std::string& expression) const;
};

}  // namespace mien::fap
