#include "mien/fap/fapu.hpp"

#include <cmath>

#include "mien/core/error.hpp"

namespace mien::fap {
namespace {

Eigen::RowVector2d mean_of(const shape::Shape& s, const std::vector<int>& idx) {
  Eigen::RowVector2d m(0, 0);
  for (int i : idx) m += s.points().row(i);
  return m / double(idx.size());
}

}  // namespace

std::map<std::string, double> fapu_values(const shape::Scheme& scheme, const shape::Shape& face) {
  if (face.size() != scheme.n_points) {
    throw InvalidArgument("measure_fapu: the face has " + std::to_string(face.size()) +
                          " points, scheme " + scheme.name + " has " +
                          std::to_string(scheme.n_points));
  }
  std::map<std::string, double> out;
  for (const auto& d : scheme.fapu) {
    const Eigen::RowVector2d delta = mean_of(face, d.to) - mean_of(face, d.from);
    out[d.name] = d.axis == "x" ? delta.x() : d.axis == "y" ? delta.y() : delta.norm();
  }
  return out;
}

std::map<std::string, double> measure_fapu(const shape::Scheme& scheme, const shape::Shape& face) {
  auto out = fapu_values(scheme, face);
  for (const auto& [name, v] : out) {
    if (!(v > 1e-9) || !std::isfinite(v)) {
      throw InvalidArgument("FAPU " + name + " is " + std::to_string(v) +
                            " on this face (it must be positive): degenerate landmarks");
    }
  }
  return out;
}

PointUnits point_units(const shape::Scheme& scheme, FapuMode mode) {
  PointUnits u;
  u.x.assign(scheme.n_points, "");
  u.y.assign(scheme.n_points, "");
  for (const auto& g : scheme.fap_groups) {
    auto& axis = g.axis == "x" ? u.x : u.y;
    const std::string unit = mode == FapuMode::kPaper         ? g.fapu
                             : mode == FapuMode::kInterOcular ? std::string("ESO")
                                                              : std::string(kPixelUnit);
    for (int p : g.points)
      if (axis[p].empty()) axis[p] = unit;
  }
  return u;
}

UnitSizes unit_sizes(const shape::Scheme& scheme, const PointUnits& units,
                     const std::map<std::string, double>& fapu) {
  auto size_of = [&](const std::string& unit) -> double {
    if (unit.empty()) return 0.0;
    if (unit == kPixelUnit) return 1.0;
    const auto it = fapu.find(unit);
    if (it == fapu.end())
      throw InvalidArgument("unit '" + unit + "' is not a FAPU of scheme " + scheme.name);
    return it->second;
  };
  UnitSizes s;
  for (int i = 0; i < scheme.n_points; ++i) {
    s.x.push_back(size_of(units.x[i]));
    s.y.push_back(size_of(units.y[i]));
  }
  return s;
}

UnitSizes unit_sizes(const shape::Scheme& scheme, const PointUnits& units,
                     const shape::Shape& face) {
  return unit_sizes(scheme, units, measure_fapu(scheme, face));
}

}  // namespace mien::fap
