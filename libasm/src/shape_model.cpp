#include "mien/shape/shape_model.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <string>

#include "mien/core/error.hpp"

namespace mien::shape {

void ShapeModelOptions::validate() const {
  if (!(variance_kept > 0.0 && variance_kept <= 1.0)) {
    throw InvalidArgument("ShapeModelOptions: variance_kept must be in (0, 1], got " +
                          std::to_string(variance_kept));
  }
  if (max_modes < 0) throw InvalidArgument("ShapeModelOptions: max_modes must be >= 0");
}

double ShapeModel::variance_explained() const {
  return total_variance > 0.0 ? eigenvalues.sum() / total_variance : 0.0;
}

Shape ShapeModel::reconstruct(const Eigen::VectorXd& b) const {
  if (b.size() != n_modes()) {
    throw InvalidArgument("ShapeModel::reconstruct: b has " + std::to_string(b.size()) +
                          " entries, the model " + std::to_string(n_modes()) + " modes");
  }
  return Shape::from_vector(mean + modes * b);
}

Eigen::VectorXd ShapeModel::project(const Eigen::VectorXd& x) const {
  if (x.size() != mean.size()) throw InvalidArgument("ShapeModel::project: size mismatch");
  return modes.transpose() * (x - mean);
}

Eigen::VectorXd ShapeModel::bounds(BoundRule rule, double k_sigma) const {
  Eigen::VectorXd lim(n_modes());
  for (int i = 0; i < n_modes(); ++i) {
    const double l = std::max(eigenvalues(i), 0.0);
    switch (rule) {
      case BoundRule::kThreeSigma:
        lim(i) = k_sigma * std::sqrt(l);
        break;
      case BoundRule::kPaperPrinted:
        lim(i) = std::sqrt(3.0) * l;
        break;
      case BoundRule::kNone:
        lim(i) = std::numeric_limits<double>::infinity();
        break;
    }
  }
  return lim;
}

namespace {

// The paper's rule: the smallest t >= 1 whose first t eigenvalues (decreasing) reach `variance`
// of `total` (all of `values` when they do not).
int modes_for_variance(const Eigen::VectorXd& values, double total, double variance) {
  int t = 0;
  double acc = 0.0;
  while (t < values.size() && (t == 0 || acc < variance * total)) acc += values(t++);
  return t;
}

}  // namespace

ShapeModel build_shape_model(const std::vector<Shape>& aligned, const Shape& mean_shape,
                             const ShapeModelOptions& options) {
  options.validate();
  if (aligned.size() < 2) {
    throw InvalidArgument("build_shape_model: needs at least 2 shapes, got " +
                          std::to_string(aligned.size()));
  }
  const Eigen::VectorXd mean = mean_shape.as_vector();
  const int d = static_cast<int>(mean.size());
  Eigen::MatrixXd data(d, static_cast<int>(aligned.size()));
  for (size_t i = 0; i < aligned.size(); ++i) {
    if (aligned[i].size() * 2 != d) throw InvalidArgument("build_shape_model: size mismatch");
    Eigen::VectorXd x = aligned[i].as_vector();
    if (options.tangent_projection) x /= x.dot(mean);  // mean has unit norm
    data.col(static_cast<int>(i)) = x - mean;
  }
  // eq (3): C = 1/N sum (x_i - mean)(x_i - mean)^T
  const Eigen::MatrixXd cov = data * data.transpose() / double(aligned.size());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  const Eigen::VectorXd values = eig.eigenvalues().reverse().cwiseMax(0.0);
  const Eigen::MatrixXd vectors = eig.eigenvectors().rowwise().reverse();
  ShapeModel m;
  m.mean = mean;
  m.total_variance = values.sum();
  int t = modes_for_variance(values, m.total_variance, options.variance_kept);
  if (options.max_modes > 0) t = std::min(t, options.max_modes);
  t = std::min<int>(t, static_cast<int>(aligned.size()) - 1);
  t = std::max(t, 1);
  m.modes = vectors.leftCols(t);
  m.eigenvalues = values.head(t);
  return m;
}

ShapeModel keep_variance(const ShapeModel& model, double variance) {
  if (!(variance > 0.0 && variance <= 1.0))
    throw InvalidArgument("keep_variance: the variance must be in (0, 1], got " +
                          std::to_string(variance));
  if (variance > model.variance_explained() + 1e-12)
    throw InvalidArgument("keep_variance: the model keeps " +
                          std::to_string(model.variance_explained()) +
                          " of the variance, less than the " + std::to_string(variance) +
                          " asked (train it with a larger --variance)");
  const int t = modes_for_variance(model.eigenvalues, model.total_variance, variance);
  ShapeModel m = model;
  m.modes = model.modes.leftCols(t);
  m.eigenvalues = model.eigenvalues.head(t);
  return m;
}

ClassicFit fit_shape_classic(const ShapeModel& model, const Shape& target,
                             const Eigen::VectorXd& limits, const Eigen::VectorXd* weights,
                             int max_iterations) {
  if (target.size() != model.n_points()) {
    throw InvalidArgument("fit_shape_classic: target has " + std::to_string(target.size()) +
                          " points, the model " + std::to_string(model.n_points()));
  }
  ClassicFit r;
  r.b = Eigen::VectorXd::Zero(model.n_modes());
  for (r.iterations = 1; r.iterations <= max_iterations; ++r.iterations) {
    const Shape x = model.reconstruct(r.b);
    r.pose = align_similarity(x, target, weights);
    Eigen::VectorXd y = r.pose.inverse().apply(target).as_vector();
    const double dot = y.dot(model.mean);
    if (dot > 0.0) y /= dot;  // tangent-space projection
    Eigen::VectorXd b = model.project(y);
    b = b.cwiseMax(-limits).cwiseMin(limits);
    const double change = (b - r.b).norm();
    r.b = b;
    if (change < 1e-7) break;
  }
  r.iterations = std::min(r.iterations, max_iterations);
  const Shape x = model.reconstruct(r.b);
  r.pose = align_similarity(x, target, weights);
  return r;
}

}  // namespace mien::shape
