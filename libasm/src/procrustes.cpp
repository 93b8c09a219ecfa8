#include "mien/shape/procrustes.hpp"

#include <string>

#include "mien/core/error.hpp"
#include "mien/shape/similarity.hpp"

namespace mien::shape {

void ProcrustesOptions::validate() const {
  if (max_iterations < 1) {
    throw InvalidArgument("ProcrustesOptions: max_iterations must be >= 1, got " +
                          std::to_string(max_iterations));
  }
  if (!(tolerance > 0.0)) throw InvalidArgument("ProcrustesOptions: tolerance must be > 0");
}

Shape normalise_shape(const Shape& s) {
  Points p = s.points().rowwise() - s.centroid();
  const double norm = p.norm();
  if (!(norm > 0.0)) throw InvalidArgument("normalise_shape: all points coincide");
  return Shape(p / norm);
}

ProcrustesResult generalised_procrustes(const std::vector<Shape>& shapes,
                                        const ProcrustesOptions& options) {
  options.validate();
  if (shapes.size() < 2) {
    throw InvalidArgument("generalised_procrustes: needs at least 2 shapes, got " +
                          std::to_string(shapes.size()));
  }
  const int n = shapes.front().size();
  for (const Shape& s : shapes) {
    if (s.size() != n) throw InvalidArgument("generalised_procrustes: shapes differ in size");
  }
  ProcrustesResult r;
  // The first shape fixes the orientation of the mean; every later mean is re-aligned onto it
  // so that the iteration cannot drift in rotation or scale.
  const Shape reference = normalise_shape(shapes.front());
  r.mean = reference;
  r.aligned.resize(shapes.size());
  for (r.iterations = 1; r.iterations <= options.max_iterations; ++r.iterations) {
    for (size_t i = 0; i < shapes.size(); ++i) {
      r.aligned[i] = align_similarity(shapes[i], r.mean).apply(shapes[i]);
    }
    Points sum = Points::Zero(n, 2);
    for (const Shape& s : r.aligned) sum += s.points();
    Shape next = normalise_shape(Shape(Points(sum / double(shapes.size()))));
    next = align_similarity(next, reference).apply(next);
    next = normalise_shape(next);
    const double change = (next.points() - r.mean.points()).norm() / std::sqrt(2.0 * n);
    r.mean = next;
    if (change < options.tolerance) {
      r.converged = true;
      break;
    }
  }
  if (r.iterations > options.max_iterations) r.iterations = options.max_iterations;
  for (size_t i = 0; i < shapes.size(); ++i) {
    r.aligned[i] = align_similarity(shapes[i], r.mean).apply(shapes[i]);
  }
  return r;
}

}  // namespace mien::shape
