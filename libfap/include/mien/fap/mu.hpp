// Eq 8 of the paper: a FAP table applied to a new neutral face with the exaggeration factors
// mu_x, mu_y. Thread-safety: pure functions.
#pragma once

#include "mien/fap/fap_table.hpp"

namespace mien::fap {

constexpr double kMaxMu = 5.0;

struct ApplyOptions {
  double mu_x = 1.0, mu_y = 1.0;  // eq 8; the paper uses mu >= 1; [0, kMaxMu] accepted
  void validate() const;
};

// eq 8 on a neutral face in image coordinates: the face is taken into the table's frame by its
// rigid points, moved by T * FAPU' * mu there (FAPU' measured on the face itself), and taken back.
shape::Shape apply_expression(const FapTable& table, const ExpressionTable& expression,
                              const shape::Shape& neutral, const ApplyOptions& options = {});

}  // namespace mien::fap
