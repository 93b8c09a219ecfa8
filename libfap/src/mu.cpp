// Eq 8: the expression's T, in the FAPU of the new face, scaled by mu.
#include "mien/fap/mu.hpp"

#include <cmath>
#include <map>

#include "mien/core/error.hpp"
#include "mien/fap/face_frame.hpp"
#include "mien/fap/fapu.hpp"
#include "mien/fap/foreshortening.hpp"

namespace mien::fap {

void ApplyOptions::validate() const {
  for (double mu : {mu_x, mu_y}) {
    if (!(mu >= 0.0 && mu <= kMaxMu)) {
      throw InvalidArgument("mu " + format_number(mu) + " is out of range [0, " +
                            format_number(kMaxMu) + "]");
    }
  }
}

shape::Shape apply_expression(const FapTable& table, const ExpressionTable& expression,
                              const shape::Shape& neutral, const ApplyOptions& options,
                              std::vector<std::string>* borrowed) {
  options.validate();
  const int n = table.scheme.n_points;
  if (neutral.size() != n || !neutral.all_finite()) {
    throw InvalidArgument("apply_expression: the face has " + std::to_string(neutral.size()) +
                          " landmarks (or non-finite ones); the table's scheme " +
                          table.scheme.name + " has " + std::to_string(n));
  }
  const shape::Similarity to_frame = rigid_alignment(table.scheme, neutral, table.reference);
  shape::Shape moved = to_frame.apply(neutral);
  // FAPU', the face's own, or the mean face's where the face's is (nearly) closed.
  std::map<std::string, double> units = fapu_values(table.scheme, moved);
  const std::map<std::string, double> mean = measure_fapu(table.scheme, table.reference);
  for (auto& [name, v] : units) {
    if (std::isfinite(v) && v >= kMinOwnUnitShare * mean.at(name)) continue;
    v = mean.at(name);
    if (borrowed) borrowed->push_back(name);
  }
  const UnitSizes sizes = unit_sizes(table.scheme, table.units, units);
  const std::vector<double> side = options.foreshorten
                                       ? side_foreshortening(table.scheme, moved, table.reference)
                                       : std::vector<double>(size_t(n), 1.0);
  for (int k = 0; k < n; ++k) {
    moved.set(k, moved.x(k) + expression.tx[k] * sizes.x[k] * side[size_t(k)] * options.mu_x,
              moved.y(k) + expression.ty[k] * sizes.y[k] * options.mu_y);
  }
  return to_frame.inverse().apply(moved);
}

}  // namespace mien::fap
