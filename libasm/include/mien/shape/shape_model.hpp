// The point distribution model: eq (2)-(4) of the paper, x = mean + P b.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <vector>

#include "mien/core/enum_names.hpp"
#include "mien/shape/shape.hpp"
#include "mien/shape/similarity.hpp"

namespace mien::shape {

struct ShapeModelOptions {
  double variance_kept = 0.98;     // smallest t with sum(lambda_1..t) / sum(lambda) >= this
  int max_modes = 0;               // 0: no cap
  bool tangent_projection = true;  // project aligned shapes onto the tangent space of the mean
  void validate() const;
};

// How the shape parameters b are held in place during a fit.
enum class BoundRule {
  kThreeSigma,    // |b_i| <= 3 sqrt(lambda_i), Cootes et al. 1995
  kPaperPrinted,  // |b_i| <= sqrt(3) lambda_i, as section 2.1 of the paper prints it
  kNone,
};
inline constexpr EnumNames<BoundRule, 3> kBoundRuleNames{{{BoundRule::kThreeSigma, "three-sigma"},
                                                          {BoundRule::kPaperPrinted, "paper"},
                                                          {BoundRule::kNone, "none"}}};
MIEN_ENUM_FUNCTIONS(BoundRule, kBoundRuleNames, bound_rule_from_string, "bound rule")

struct ShapeModel {
  Eigen::VectorXd mean;         // 2n, centred, unit norm, layout (x0, y0, x1, y1, ...)
  Eigen::MatrixXd modes;        // 2n x t, orthonormal columns P_i
  Eigen::VectorXd eigenvalues;  // t, lambda_i in decreasing order
  double total_variance = 0.0;  // sum of all eigenvalues

  int n_points() const { return static_cast<int>(mean.size() / 2); }
  int n_modes() const { return static_cast<int>(modes.cols()); }
  double variance_explained() const;
  Shape mean_shape() const { return Shape::from_vector(mean); }
  // x = mean + P b (model frame).
  Shape reconstruct(const Eigen::VectorXd& b) const;
  // b = P^T (x - mean) for a shape already in the model frame.
  Eigen::VectorXd project(const Eigen::VectorXd& x) const;
  // The per-mode limit of |b_i| under `rule` (infinity for kNone).
  Eigen::VectorXd bounds(BoundRule rule, double k_sigma = 3.0) const;
};

// The same model with only its first modes, the fewest whose variance is at least `variance` of
// the total (the rule build_shape_model applies): what training at `variance` gives, without
// training again. Throws InvalidArgument when `variance` is outside (0, 1] or more than the model
// keeps (modes it dropped cannot come back).
ShapeModel keep_variance(const ShapeModel& model, double variance);

// Builds the model from shapes already aligned by generalised_procrustes onto `mean`.
ShapeModel build_shape_model(const std::vector<Shape>& aligned, const Shape& mean,
                             const ShapeModelOptions& options = {});

// Best pose T and parameters b with T(mean + P b) ~ target (Cootes et al. 1995, Appendix B),
// b clamped to `limits`. Iterates the closed-form alignment / projection to convergence.
struct ClassicFit {
  Similarity pose;
  Eigen::VectorXd b;
  int iterations = 0;
};
ClassicFit fit_shape_classic(const ShapeModel& model, const Shape& target,
                             const Eigen::VectorXd& limits,
                             const Eigen::VectorXd* weights = nullptr, int max_iterations = 20);

}  // namespace mien::shape
