#include "mien/fap/fap_table.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "mien/core/error.hpp"
#include "mien/fap/face_frame.hpp"

namespace mien::fap {
namespace {

using shape::Points;
using shape::Shape;

Shape mean_of(const std::vector<Shape>& shapes) {
  Points sum = Points::Zero(shapes.front().size(), 2);
  for (const auto& s : shapes) sum += s.points();
  return Shape(Points(sum / double(shapes.size())));
}

// eq 7: the displacement from `neutral` to `expressed`, per point and axis, in `sizes` units.
void displacement(const Shape& neutral, const Shape& expressed, const UnitSizes& sizes,
                  Eigen::VectorXd& tx, Eigen::VectorXd& ty) {
  const int n = neutral.size();
  tx = Eigen::VectorXd::Zero(n);
  ty = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; ++k) {
    if (sizes.x[k] > 0) tx[k] = (expressed.x(k) - neutral.x(k)) / sizes.x[k];
    if (sizes.y[k] > 0) ty[k] = (expressed.y(k) - neutral.y(k)) / sizes.y[k];
  }
}

Eigen::VectorXd spread(const std::vector<Eigen::VectorXd>& samples, const Eigen::VectorXd& mean) {
  Eigen::VectorXd var = Eigen::VectorXd::Zero(mean.size());
  for (const auto& s : samples) var += (s - mean).cwiseAbs2();
  return samples.size() > 1 ? (var / double(samples.size() - 1)).cwiseSqrt() : var;
}

// Aligned shapes grouped by subject, for one expression.
using BySubject = std::map<std::string, std::vector<Shape>>;

}  // namespace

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

void LearnOptions::validate() const {
  if (min_subjects < 1)
    throw InvalidArgument("LearnOptions: min_subjects " + std::to_string(min_subjects) + " < 1");
}

void ApplyOptions::validate() const {
  for (double mu : {mu_x, mu_y}) {
    if (!(mu >= 0.0 && mu <= kMaxMu)) {
      throw InvalidArgument("mu " + std::to_string(mu) + " is out of range [0, " +
                            std::to_string(kMaxMu).substr(0, 3) + "]");
    }
  }
}

FapTable learn_fap_table(const shape::Scheme& scheme, const std::vector<LabelledShape>& set,
                         const LearnOptions& options) {
  options.validate();
  for (const auto& s : set) {
    if (s.shape.size() != scheme.n_points || !s.shape.all_finite()) {
      throw InvalidArgument("learn_fap_table: subject " + s.subject + " (" + s.expression +
                            ") has " + std::to_string(s.shape.size()) +
                            " landmarks or non-finite ones; scheme " + scheme.name + " has " +
                            std::to_string(scheme.n_points));
    }
  }
  std::vector<Shape> neutrals;
  std::set<std::string> neutral_subjects;
  for (const auto& s : set) {
    if (s.expression == "neutral") {
      neutrals.push_back(s.shape);
      neutral_subjects.insert(s.subject);
    }
  }
  if (neutrals.empty())
    throw InvalidArgument("the expression set has no neutral faces: FAP tables measure from them");

  FapTable table;
  table.scheme = scheme;
  table.rule = options.rule;
  table.fapu_mode = options.fapu;
  table.units = point_units(scheme, options.fapu);
  table.reference = rigid_mean(scheme, neutrals);
  table.n_neutral_images = int(neutrals.size());
  table.n_neutral_subjects = int(neutral_subjects.size());

  // Every face in the reference frame, by its rigid points (eq 6's "aligned in one frame").
  std::map<std::string, BySubject> aligned;
  for (const auto& s : set) {
    const Shape a = rigid_alignment(scheme, s.shape, table.reference).apply(s.shape);
    aligned[s.expression][s.subject].push_back(a);
  }
  std::vector<std::string> wanted = options.expressions;
  if (wanted.empty()) {
    for (const auto& [name, _] : aligned)
      if (name != "neutral") wanted.push_back(name);
  }
  const BySubject& neutral_by_subject = aligned["neutral"];
  const Shape mean_neutral = [&] {
    std::vector<Shape> all;
    for (const auto& [_, shapes] : neutral_by_subject)
      all.insert(all.end(), shapes.begin(), shapes.end());
    return mean_of(all);
  }();
  const UnitSizes mean_units = unit_sizes(scheme, table.units, mean_neutral);

  for (const auto& name : wanted) {
    if (name == "neutral") continue;
    const auto it = aligned.find(name);
    if (it == aligned.end())
      throw InvalidArgument("the expression set has no '" + name + "' faces");
    ExpressionTable e;
    e.name = name;
    std::vector<Eigen::VectorXd> per_x, per_y;
    std::vector<Shape> all_expressed;
    for (const auto& [subject, shapes] : it->second) {
      const Shape expressed = mean_of(shapes);
      Eigen::VectorXd tx, ty;
      if (options.rule == LearnRule::kPaired) {
        const auto n = neutral_by_subject.find(subject);
        if (n == neutral_by_subject.end()) continue;  // no own neutral: not usable
        const Shape own = mean_of(n->second);
        displacement(own, expressed, unit_sizes(scheme, table.units, own), tx, ty);
      } else {
        displacement(mean_neutral, expressed, mean_units, tx, ty);
      }
      per_x.push_back(tx);
      per_y.push_back(ty);
      e.n_images += int(shapes.size());
      all_expressed.insert(all_expressed.end(), shapes.begin(), shapes.end());
      ++e.n_subjects;
    }
    if (e.n_subjects < options.min_subjects) {
      throw InvalidArgument(
          "expression '" + name + "' has " + std::to_string(e.n_subjects) + " usable subject(s)" +
          (options.rule == LearnRule::kPaired ? " with a neutral face" : "") + ", at least " +
          std::to_string(options.min_subjects) + " are needed for a table");
    }
    if (options.rule == LearnRule::kPaired) {
      e.tx = Eigen::VectorXd::Zero(scheme.n_points);
      e.ty = e.tx;
      for (size_t i = 0; i < per_x.size(); ++i) e.tx += per_x[i], e.ty += per_y[i];
      e.tx /= double(per_x.size());
      e.ty /= double(per_y.size());
    } else {
      // The paper: the mean over all images of the expression against the mean neutral.
      displacement(mean_neutral, mean_of(all_expressed), mean_units, e.tx, e.ty);
    }
    e.spread_x = spread(per_x, e.tx);
    e.spread_y = spread(per_y, e.ty);
    table.expressions.push_back(std::move(e));
  }
  if (table.expressions.empty())
    throw InvalidArgument("the expression set has neutral faces only: nothing to learn");
  return table;
}

Shape apply_expression(const FapTable& table, const ExpressionTable& expression,
                       const Shape& neutral, const ApplyOptions& options) {
  options.validate();
  const int n = table.scheme.n_points;
  if (neutral.size() != n || !neutral.all_finite()) {
    throw InvalidArgument("apply_expression: the face has " + std::to_string(neutral.size()) +
                          " landmarks (or non-finite ones); the table's scheme " +
                          table.scheme.name + " has " + std::to_string(n));
  }
  const shape::Similarity to_frame = rigid_alignment(table.scheme, neutral, table.reference);
  Shape moved = to_frame.apply(neutral);
  const UnitSizes sizes = unit_sizes(table.scheme, table.units, moved);  // FAPU'
  for (int k = 0; k < n; ++k) {
    moved.set(k, moved.x(k) + expression.tx[k] * sizes.x[k] * options.mu_x,
              moved.y(k) + expression.ty[k] * sizes.y[k] * options.mu_y);
  }
  return to_frame.inverse().apply(moved);
}

}  // namespace mien::fap
