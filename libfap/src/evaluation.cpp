#include "mien/fap/evaluation.hpp"

#include <set>

#include "mien/core/error.hpp"
#include "mien/fap/face_frame.hpp"
#include "mien/fap/fap_learn.hpp"
#include "mien/fap/mu.hpp"

namespace mien::fap {

std::map<std::string, double> region_errors(const shape::Scheme& scheme, const shape::Shape& shape,
                                            const shape::Shape& truth,
                                            const shape::Shape& reference,
                                            const std::vector<std::string>& regions) {
  const auto& c = scheme.outer_eye_corners;
  const double norm = (reference.points().row(c[0]) - reference.points().row(c[1])).norm();
  if (!(norm > 0)) throw InvalidArgument("region_errors: the outer eye corners coincide");
  auto error_on = [&](const std::vector<int>& idx) {
    double sum = 0;
    for (int i : idx) sum += (shape.points().row(i) - truth.points().row(i)).norm();
    return sum / double(idx.size()) / norm;
  };
  std::map<std::string, double> out;
  for (const auto& r : regions) {
    const auto it = scheme.regions.find(r);
    if (it == scheme.regions.end())
      throw InvalidArgument("scheme " + scheme.name + " has no region '" + r + "'");
    out[r] = error_on(it->second);
  }
  std::vector<int> all(scheme.n_points);
  for (int i = 0; i < scheme.n_points; ++i) all[i] = i;
  out["all"] = error_on(all);
  return out;
}

namespace {

// One case: the expression of `table` applied to the subject's neutral face, against the real one.
LosoCase make_case(const std::shared_ptr<const FapTable>& shared, const ExpressionTable& expression,
                   const std::vector<LabelledShape>& set, int neutral, int expressed,
                   const LosoOptions& options) {
  const FapTable& table = *shared;
  const shape::Scheme& scheme = table.scheme;
  LosoCase c;
  c.subject = set[expressed].subject;
  c.expression = set[expressed].expression;
  c.neutral_index = neutral;
  c.expressed_index = expressed;
  const shape::Shape& n = set[neutral].shape;
  const shape::Shape& real = set[expressed].shape;
  c.synthesised = apply_expression(table, expression, n, options.apply);
  c.real_aligned = rigid_alignment(scheme, real, n).apply(real);
  c.error = region_errors(scheme, c.synthesised, c.real_aligned, n, options.regions);
  c.baseline = region_errors(scheme, n, c.real_aligned, n, options.regions);
  c.table = shared;
  return c;
}

}  // namespace

std::vector<LosoCase> table_cases(const FapTable& table, const std::vector<LabelledShape>& set,
                                  const LosoOptions& options) {
  options.apply.validate();
  std::map<std::string, int> neutral;
  for (size_t i = 0; i < set.size(); ++i)
    if (set[i].expression == "neutral") neutral.emplace(set[i].subject, int(i));
  std::vector<LosoCase> out;
  const auto shared = std::make_shared<const FapTable>(table);
  std::set<std::pair<std::string, std::string>> done;
  for (size_t i = 0; i < set.size(); ++i) {
    const auto& s = set[i];
    const auto n = neutral.find(s.subject);
    if (s.expression == "neutral" || n == neutral.end() || !table.has(s.expression)) continue;
    if (!done.insert({s.subject, s.expression}).second) continue;
    out.push_back(make_case(shared, table.find(s.expression), set, n->second, int(i), options));
  }
  if (out.empty())
    throw InvalidArgument("no subject has a neutral face and an expression the table has");
  return out;
}

std::vector<LosoCase> leave_one_subject_out(const shape::Scheme& scheme,
                                            const std::vector<LabelledShape>& set,
                                            const LosoOptions& options,
                                            const std::vector<LabelledShape>* learn_from) {
  options.apply.validate();
  if (learn_from && learn_from->size() != set.size())
    throw InvalidArgument("leave-one-subject-out: " + std::to_string(learn_from->size()) +
                          " shapes to learn from for " + std::to_string(set.size()) + " samples");
  const std::vector<LabelledShape>& teaching = learn_from ? *learn_from : set;
  std::set<std::string> subjects;
  for (const auto& s : set) subjects.insert(s.subject);
  std::vector<LosoCase> cases;
  for (const auto& subject : subjects) {
    int neutral = -1;
    std::map<std::string, int> expressed;  // the subject's first image of each expression
    std::vector<LabelledShape> others;
    for (size_t i = 0; i < set.size(); ++i) {
      if (set[i].subject != subject) {
        others.push_back(teaching[i]);
      } else if (set[i].expression == "neutral") {
        if (neutral < 0) neutral = int(i);
      } else {
        expressed.emplace(set[i].expression, int(i));
      }
    }
    if (neutral < 0 || expressed.empty()) continue;
    for (const auto& [expression, index] : expressed) {
      LearnOptions lo = options.learn;
      lo.expressions = {expression};
      FapTable table;
      try {
        table = learn_fap_table(scheme, others, lo);
      } catch (const InvalidArgument&) {
        continue;  // too few other subjects show this expression
      }
      const auto shared = std::make_shared<const FapTable>(std::move(table));
      cases.push_back(make_case(shared, shared->expressions.front(), set, neutral, index, options));
    }
  }
  if (cases.empty()) {
    throw InvalidArgument(
        "leave-one-subject-out: no subject has a neutral and an expressed face that the other "
        "subjects also show");
  }
  return cases;
}

}  // namespace mien::fap
