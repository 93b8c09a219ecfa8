// Eq 8 of the paper: a FAP table applied to a new neutral face with the exaggeration factors
// mu_x, mu_y. Thread-safety: pure functions.
#pragma once

#include <string>
#include <vector>

#include "mien/fap/fap_table.hpp"

namespace mien::fap {

constexpr double kMaxMu = 5.0;

struct ApplyOptions {
  double mu_x = 1.0, mu_y = 1.0;  // eq 8; the paper uses mu >= 1; [0, kMaxMu] accepted
  // Each x move scaled by its side's foreshortening (foreshortening.hpp), so that a turned face's
  // far side moves less and its near side more; false: eq 8 as printed, both sides alike.
  bool foreshorten = true;
  void validate() const;
};

// A FAPU of a new face below this share of the table's mean neutral face's (in the same frame)
// is the mean face's: a neutral photo with closed eyes has an IRISDO of about 0 (or below, the
// lids' points crossed), which would hold its lids still or make the unit negative.
constexpr double kMinOwnUnitShare = 0.25;

// eq 8 on a neutral face in image coordinates: the face is taken into the table's frame by its
// rigid points, moved by T * FAPU' * mu there (FAPU' measured on the face itself, but for units
// under kMinOwnUnitShare of the mean face's, whose names go to `borrowed` when given), and taken
// back. With `foreshorten`, each x move is also scaled by side_foreshortening().
shape::Shape apply_expression(const FapTable& table, const ExpressionTable& expression,
                              const shape::Shape& neutral, const ApplyOptions& options = {},
                              std::vector<std::string>* borrowed = nullptr);

}  // namespace mien::fap
