// Learning FAP tables: eq 6 (every face aligned into one frame by its rigid points) and eq 7 (the
// mean displacement from neutral, in FAPU).
#include "mien/fap/fap_learn.hpp"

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

void check_shapes(const shape::Scheme& scheme, const std::vector<LabelledShape>& set) {
  for (const auto& s : set) {
    if (s.shape.size() != scheme.n_points || !s.shape.all_finite()) {
      throw InvalidArgument("learn_fap_table: subject " + s.subject + " (" + s.expression +
                            ") has " + std::to_string(s.shape.size()) +
                            " landmarks or non-finite ones; scheme " + scheme.name + " has " +
                            std::to_string(scheme.n_points));
    }
  }
}

// The table's frame: units, and the reference made from the neutral faces.
FapTable table_frame(const shape::Scheme& scheme, const std::vector<LabelledShape>& set,
                     const LearnOptions& options) {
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
  return table;
}

// What every expression is measured against.
struct NeutralFrame {
  const BySubject* by_subject;
  Shape mean;
  UnitSizes mean_units;
};

// Each subject's own move: from its own neutral face to its expression, in its own units (eq 7
// per subject). Subjects without a neutral face are left out.
struct OwnMoves {
  std::vector<Eigen::VectorXd> x, y;
};
OwnMoves own_moves(const FapTable& table, const BySubject& expressed_by_subject,
                   const BySubject& neutral_by_subject) {
  OwnMoves moves;
  for (const auto& [subject, shapes] : expressed_by_subject) {
    const auto n = neutral_by_subject.find(subject);
    if (n == neutral_by_subject.end()) continue;
    const Shape own = mean_of(n->second);
    Eigen::VectorXd tx, ty;
    displacement(own, mean_of(shapes), unit_sizes(table.scheme, table.units, own), tx, ty);
    moves.x.push_back(tx);
    moves.y.push_back(ty);
  }
  return moves;
}

// LearnOptions::shrink: from the subjects' own (paired) moves, whatever the rule.
void shrink_towards_zero(const OwnMoves& own, double weight, ExpressionTable& e) {
  if (own.x.size() < 2) return;
  const double n = double(own.x.size());
  auto mean = [&](const std::vector<Eigen::VectorXd>& v) {
    Eigen::VectorXd m = Eigen::VectorXd::Zero(v.front().size());
    for (const auto& x : v) m += x;
    return Eigen::VectorXd(m / n);
  };
  auto shrink = [&](Eigen::VectorXd& t, const std::vector<Eigen::VectorXd>& moves) {
    const Eigen::VectorXd s = spread(moves, mean(moves));
    for (int k = 0; k < t.size(); ++k) {
      const double t2 = t[k] * t[k], noise = weight * s[k] * s[k] / n;
      if (t2 + noise > 0) t[k] *= t2 / (t2 + noise);
    }
  };
  shrink(e.tx, own.x);
  shrink(e.ty, own.y);
}

// Every face in the table's reference frame by its rigid points (eq 6), by expression and subject.
std::map<std::string, BySubject> aligned_by_expression(const FapTable& table,
                                                       const std::vector<LabelledShape>& set) {
  std::map<std::string, BySubject> aligned;
  for (const auto& s : set) {
    const Shape a = rigid_alignment(table.scheme, s.shape, table.reference).apply(s.shape);
    aligned[s.expression][s.subject].push_back(a);
  }
  return aligned;
}

// The mean-shape rule's neutral for one expression: the mean neutral face of the subjects that
// show it. With one set laid out as JAFFE (every subject neutral and expressive) that is every
// neutral face, as the paper has it; with sets pooled, an expression only some show (Yale's sad
// beside London's smiles) is not measured against the other subjects' faces, whose mean differs
// from its own subjects' by more than the expression moves (Yale's sad jaw by 0.16 MNSO). All
// neutral faces where none of its subjects has one.
NeutralFrame neutral_of_subjects(const FapTable& table, const BySubject& expressed_by_subject,
                                 const NeutralFrame& all) {
  std::vector<Shape> own;
  for (const auto& [subject, _] : expressed_by_subject) {
    const auto n = all.by_subject->find(subject);
    if (n != all.by_subject->end()) own.insert(own.end(), n->second.begin(), n->second.end());
  }
  if (own.empty()) return all;
  NeutralFrame f{all.by_subject, mean_of(own), UnitSizes()};
  f.mean_units = unit_sizes(table.scheme, table.units, f.mean);
  return f;
}

// eq 7 for one expression, from the aligned shapes of its subjects.
ExpressionTable learn_expression(const FapTable& table, const std::string& name,
                                 const BySubject& expressed_by_subject, const NeutralFrame& all,
                                 const LearnOptions& options) {
  ExpressionTable e;
  e.name = name;
  const NeutralFrame neutral = neutral_of_subjects(table, expressed_by_subject, all);
  std::vector<Eigen::VectorXd> per_x, per_y;
  std::vector<Shape> all_expressed;
  for (const auto& [subject, shapes] : expressed_by_subject) {
    const Shape expressed = mean_of(shapes);
    Eigen::VectorXd tx, ty;
    if (options.rule == LearnRule::kPaired) {
      const auto n = neutral.by_subject->find(subject);
      if (n == neutral.by_subject->end()) continue;  // no own neutral: not usable
      const Shape own = mean_of(n->second);
      displacement(own, expressed, unit_sizes(table.scheme, table.units, own), tx, ty);
    } else {
      displacement(neutral.mean, expressed, neutral.mean_units, tx, ty);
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
    e.tx = Eigen::VectorXd::Zero(table.scheme.n_points);
    e.ty = e.tx;
    for (size_t i = 0; i < per_x.size(); ++i) e.tx += per_x[i], e.ty += per_y[i];
    e.tx /= double(per_x.size());
    e.ty /= double(per_y.size());
  } else {
    // The paper: the mean over all images of the expression against the mean neutral (of the
    // expression's subjects).
    displacement(neutral.mean, mean_of(all_expressed), neutral.mean_units, e.tx, e.ty);
  }
  e.spread_x = spread(per_x, e.tx);
  e.spread_y = spread(per_y, e.ty);
  if (options.shrink > 0)
    shrink_towards_zero(own_moves(table, expressed_by_subject, *neutral.by_subject), options.shrink,
                        e);
  return e;
}

}  // namespace

void LearnOptions::validate() const {
  check(min_subjects >= 1, "LearnOptions", "min_subjects", min_subjects, ">= 1");
  check(shrink >= 0 && shrink <= 100, "LearnOptions", "shrink", shrink, "[0, 100]");
}

FapTable learn_fap_table(const shape::Scheme& scheme, const std::vector<LabelledShape>& set,
                         const LearnOptions& options) {
  options.validate();
  check_shapes(scheme, set);
  FapTable table = table_frame(scheme, set, options);
  std::map<std::string, BySubject> aligned = aligned_by_expression(table, set);
  std::vector<std::string> wanted = options.expressions;
  if (wanted.empty()) {
    for (const auto& [name, _] : aligned)
      if (name != "neutral") wanted.push_back(name);
  }
  NeutralFrame neutral{&aligned["neutral"], Shape(), UnitSizes()};
  std::vector<Shape> all_neutral;
  for (const auto& [_, shapes] : *neutral.by_subject)
    all_neutral.insert(all_neutral.end(), shapes.begin(), shapes.end());
  neutral.mean = mean_of(all_neutral);
  neutral.mean_units = unit_sizes(scheme, table.units, neutral.mean);
  for (const auto& name : wanted) {
    if (name == "neutral") continue;
    const auto it = aligned.find(name);
    if (it == aligned.end())
      throw InvalidArgument("the expression set has no '" + name + "' faces");
    table.expressions.push_back(learn_expression(table, name, it->second, neutral, options));
  }
  if (table.expressions.empty())
    throw InvalidArgument("the expression set has neutral faces only: nothing to learn");
  return table;
}

GroupStatistics group_statistics(const FapTable& table, const ExpressionTable& e,
                                 const shape::FapGroup& g) {
  GroupStatistics s;
  for (int p : g.points) {
    const double v = g.axis == "x" ? e.tx[p] : e.ty[p];
    s.mean_t += v, s.mean_abs_t += std::abs(v);
    s.mean_spread += g.axis == "x" ? e.spread_x[p] : e.spread_y[p];
  }
  const double n = double(g.points.size());
  s.mean_t /= n, s.mean_abs_t /= n, s.mean_spread /= n;
  s.unit = g.axis == "x" ? table.units.x[g.points.front()] : table.units.y[g.points.front()];
  return s;
}

MoveAgreement move_agreement(const FapTable& table, const std::vector<LabelledShape>& set,
                             const std::string& expression,
                             const std::vector<shape::FapGroup>& groups) {
  check_shapes(table.scheme, set);
  if (table.reference.size() != table.scheme.n_points)
    throw InvalidArgument("move_agreement: the table has no reference shape");
  auto aligned = aligned_by_expression(table, set);
  const auto expressed = aligned.find(expression);
  if (expressed == aligned.end() || expression == "neutral")
    throw InvalidArgument("move_agreement: the expression set has no '" + expression + "' faces");
  const OwnMoves own = own_moves(table, expressed->second, aligned["neutral"]);
  MoveAgreement a;
  a.subjects = int(own.x.size());
  if (a.subjects < 2) return a;
  // Over the groups' coordinates: sum_{i != j} <d_i, d_j> = |sum d|^2 - sum |d|^2.
  double squares = 0, total_squared = 0;
  for (const auto& g : groups) {
    const auto& moves = g.axis == "x" ? own.x : own.y;
    for (int p : g.points) {
      double sum = 0;
      for (const auto& d : moves) sum += d[p], squares += d[p] * d[p];
      total_squared += sum * sum;
    }
  }
  const double n = double(a.subjects);
  if (squares > 0) a.agreement = (total_squared - squares) / ((n - 1) * squares);
  return a;
}

std::vector<std::pair<std::string, MoveAgreement>> move_agreements(
    const FapTable& table, const std::vector<LabelledShape>& set) {
  std::vector<std::pair<std::string, MoveAgreement>> out;
  for (const auto& e : table.expressions) {
    const MoveAgreement a = move_agreement(table, set, e.name, table.scheme.fap_groups);
    if (a.subjects >= 2) out.emplace_back(e.name, a);
  }
  return out;
}

}  // namespace mien::fap
