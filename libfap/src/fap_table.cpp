#include "mien/fap/fap_table.hpp"

#include "mien/core/error.hpp"

namespace mien::fap {

std::vector<std::string> FapTable::expression_names() const {
  std::vector<std::string> out;
  for (const auto& e : expressions) out.push_back(e.name);
  return out;
}

bool FapTable::has(const std::string& expression) const {
  for (const auto& e : expressions)
    if (e.name == expression) return true;
  return false;
}

const ExpressionTable& FapTable::find(const std::string& expression) const {
  for (const auto& e : expressions)
    if (e.name == expression) return e;
  std::string names;
  for (const auto& e : expressions) names += (names.empty() ? "" : ", ") + e.name;
  throw InvalidArgument("expression '" + expression + "' is not in the FAP table (it has: " +
                        names + "); learn it with mien-fap-learn from a set that shows it");
}

}  // namespace mien::fap
