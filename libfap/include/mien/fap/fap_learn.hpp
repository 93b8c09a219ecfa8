// Learning FAP tables (eq 5-7 of the paper) from a labelled expression set, and the per-group
// statistics of a learned table (Table 1's groups). Thread-safety: pure functions.
#pragma once

#include <string>
#include <vector>

#include "mien/fap/fap_table.hpp"

namespace mien::fap {

// One labelled face of the training set, its landmarks in image coordinates.
struct LabelledShape {
  std::string subject, expression;
  shape::Shape shape;
};

struct LearnOptions {
  LearnRule rule = LearnRule::kMeanShape;
  FapuMode fapu = FapuMode::kPaper;
  int min_subjects = 2;  // an expression seen on fewer subjects is an error
  // Shrink T towards 0 per point and axis by T^2 / (T^2 + shrink * s^2 / n), s the spread of the
  // subjects' own (paired) moves over the n subjects with a neutral face: a move the subjects agree
  // on stays, one they disagree on (a subtle expression, noisy landmarks) fades. 0: eq 7 as
  // printed; 1: the squared-error-optimal factor if T were exact; larger: more caution.
  double shrink = 0.0;
  std::vector<std::string> expressions;  // normalised names to learn; empty: all but neutral
  void validate() const;
};

// Learns one table per expression. Throws InvalidArgument for a set without neutral faces, an
// expression with fewer than min_subjects subjects (or, for the paired rule, subjects that have
// it and a neutral face), or a requested expression the set lacks.
FapTable learn_fap_table(const shape::Scheme& scheme, const std::vector<LabelledShape>& set,
                         const LearnOptions& options = {});

// The learned T of one expression over one FAP group (Table 1's rows): mean |T| and mean signed
// T over the group's points along its axis, the mean spread over subjects, and the unit.
struct GroupStatistics {
  double mean_abs_t = 0, mean_t = 0, mean_spread = 0;
  std::string unit;
};
GroupStatistics group_statistics(const FapTable& table, const ExpressionTable& expression,
                                 const shape::FapGroup& group);

}  // namespace mien::fap
