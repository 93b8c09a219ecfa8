#include "mien/core/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace mien {

std::string format_number(double v) {
  // The shortest %g form that reads back as v ("80", not "8e+01"; "0.05").
  std::string best;
  char buf[32];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    const bool exact = std::strtod(buf, nullptr) == v || v != v;
    if (exact && (best.empty() || std::string(buf).size() < best.size())) best = buf;
  }
  if (best.empty()) best = buf;
  return best;
}

}  // namespace mien
