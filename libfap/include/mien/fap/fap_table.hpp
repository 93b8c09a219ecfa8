// FAP tables (section 2.2.2 of the paper): per expression, the displacement T of every landmark
// from neutral in FAPU of the neutral face (eq 6-7), learned from a labelled set, and applied to
// a new neutral face with the exaggeration factors mu_x, mu_y (eq 8).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mien/core/enum_names.hpp"
#include "mien/core/provenance.hpp"
#include "mien/fap/fapu.hpp"
#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::fap {

enum class LearnRule {
  kMeanShape,  // the paper's: mean aligned expression shape minus mean aligned neutral shape
  kPaired,     // each subject's own neutral -> expression displacement, averaged over subjects
};
inline constexpr EnumNames<LearnRule, 3> kLearnRuleNames{{
    {LearnRule::kMeanShape, "mean-shape"},
    {LearnRule::kPaired, "paired"},
    {LearnRule::kMeanShape, "paper"},
}};
inline const char* to_string(LearnRule v) { return enum_name(kLearnRuleNames, v); }
inline LearnRule learn_rule_from_string(const std::string& s) {
  return enum_parse(kLearnRuleNames, s, "learning rule");
}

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

  std::vector<std::string> expression_names() const;
  bool has(const std::string& expression) const;
  // Throws InvalidArgument naming the expressions the table has if `expression` is not one.
  const ExpressionTable& find(const std::string& expression) const;
};

// One labelled face of the training set, its landmarks in image coordinates.
struct LabelledShape {
  std::string subject, expression;
  shape::Shape shape;
};

struct LearnOptions {
  LearnRule rule = LearnRule::kMeanShape;
  FapuMode fapu = FapuMode::kPaper;
  int min_subjects = 2;                  // an expression seen on fewer subjects is an error
  std::vector<std::string> expressions;  // normalised names to learn; empty: all but neutral
  void validate() const;
};

// Learns one table per expression. Throws InvalidArgument for a set without neutral faces, an
// expression with fewer than min_subjects subjects (or, for the paired rule, subjects that have
// it and a neutral face), or a requested expression the set lacks.
FapTable learn_fap_table(const shape::Scheme& scheme, const std::vector<LabelledShape>& set,
                         const LearnOptions& options = {});

constexpr double kMaxMu = 5.0;

struct ApplyOptions {
  double mu_x = 1.0, mu_y = 1.0;  // eq 8; the paper uses mu >= 1; [0, kMaxMu] accepted
  void validate() const;
};

// eq 8 on a neutral face in image coordinates: the face is taken into the table's frame by its
// rigid points, moved by T * FAPU' * mu there (FAPU' measured on the face itself), and taken back.
shape::Shape apply_expression(const FapTable& table, const ExpressionTable& expression,
                              const shape::Shape& neutral, const ApplyOptions& options = {});

constexpr int kFapTableFormatVersion = 1;
void save_fap_table(const std::string& path, const FapTable& table);
// Throws IoError/FormatError naming the file and the key for a missing, foreign, newer, truncated
// or inconsistent file.
FapTable load_fap_table(const std::string& path);

}  // namespace mien::fap
