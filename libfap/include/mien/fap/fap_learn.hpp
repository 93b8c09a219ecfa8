// Learning FAP tables (eq 5-7 of the paper) from a labelled expression set, and the per-group
// statistics of a learned table (Table 1's groups). Thread-safety: pure functions.
#pragma once

#include <string>
#include <utility>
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

// How far the subjects agree on an expression's move, over the coordinates of `groups` (each
// group's points along its axis): the mean inner product of two different subjects' own moves
// (from their own neutral face, in their own units) over the mean squared move. 1: every subject
// moves alike; about 0: the moves are unrelated, and their mean is noise; below 0: they disagree.
// It tells whether a learned move carries to a face the set never saw: left out one subject at a
// time, the mean of the other subjects' moves is nearer the left-out subject's move than no move
// at all (summed squared error over the subjects) exactly when the agreement exceeds 1 / n, and a
// shrunken mean can be only when it exceeds 0. Subjects without a neutral face do not count.
struct MoveAgreement {
  double agreement = 0;  // 0 with fewer than two subjects or no move
  int subjects = 0;      // with the expression and a neutral face
  // The mean of the others' moves beats no move on a left-out subject (agreement above 1 / n).
  bool carries() const { return subjects >= 2 && agreement > 1.0 / subjects; }
};
// `table` gives the frame and units (the table learned from `set`). Throws InvalidArgument for a
// set the scheme does not fit or that lacks the expression.
MoveAgreement move_agreement(const FapTable& table, const std::vector<LabelledShape>& set,
                             const std::string& expression,
                             const std::vector<shape::FapGroup>& groups);
// Every expression of `table` seen on two or more subjects with a neutral face, in the table's
// order, with its agreement over all the scheme's groups.
std::vector<std::pair<std::string, MoveAgreement>> move_agreements(
    const FapTable& table, const std::vector<LabelledShape>& set);

}  // namespace mien::fap
