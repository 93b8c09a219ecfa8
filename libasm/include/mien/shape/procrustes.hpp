// Generalised Procrustes analysis (Cootes et al. 1995, section 3.2): the paper's alignment step
// before eq (2).
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <vector>

#include "mien/shape/shape.hpp"

namespace mien::shape {

struct ProcrustesOptions {
  int max_iterations = 100;
  // Converged when the mean shape moves by less than this (unit-norm frame, RMS per coordinate).
  double tolerance = 1e-9;
  void validate() const;
};

struct ProcrustesResult {
  Shape mean;                  // centred at the origin, unit Frobenius norm
  std::vector<Shape> aligned;  // every input aligned onto `mean`
  int iterations = 0;
  bool converged = false;
};

// Centres `s` on the origin and scales it to unit Frobenius norm.
Shape normalise_shape(const Shape& s);

ProcrustesResult generalised_procrustes(const std::vector<Shape>& shapes,
                                        const ProcrustesOptions& options = {});

}  // namespace mien::shape
