// eq (4) with the parameter bounds of the paper's fitting step 3, solved as a bounded robust least
// squares problem: min over pose, b of sum_i huber(|T(mean_i + P_i b) - y_i|^2), |b_j| <= limit_j,
// optionally with the Gaussian prior sum_j (sigma b_j)^2 / lambda_j of a MAP fit.
#include <ceres/ceres.h>

#include "mien/core/error.hpp"
#include "mien/shape/fit.hpp"

namespace mien::shape {
namespace {

class PointResidual : public ceres::CostFunction {
 public:
  PointResidual(const ShapeModel& model, int point, double tx, double ty)
      : model_(model), point_(point), target_x_(tx), target_y_(ty) {
    set_num_residuals(2);
    mutable_parameter_block_sizes()->push_back(4);
    mutable_parameter_block_sizes()->push_back(model.n_modes());
  }

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const double* pose = params[0];  // a, b, tx, ty
    const int t = model_.n_modes();
    const Eigen::Map<const Eigen::VectorXd> b(params[1], t);
    const auto px = model_.modes.row(2 * point_);
    const auto py = model_.modes.row(2 * point_ + 1);
    const double x = model_.mean(2 * point_) + px.dot(b);
    const double y = model_.mean(2 * point_ + 1) + py.dot(b);
    residuals[0] = pose[0] * x - pose[1] * y + pose[2] - target_x_;
    residuals[1] = pose[1] * x + pose[0] * y + pose[3] - target_y_;
    if (jacobians) {
      if (jacobians[0]) {
        double* j = jacobians[0];
        j[0] = x, j[1] = -y, j[2] = 1.0, j[3] = 0.0;
        j[4] = y, j[5] = x, j[6] = 0.0, j[7] = 1.0;
      }
      if (jacobians[1]) {
        Eigen::Map<Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::RowMajor>> j(jacobians[1], 2, t);
        j.row(0) = pose[0] * px - pose[1] * py;
        j.row(1) = pose[1] * px + pose[0] * py;
      }
    }
    return true;
  }

 private:
  const ShapeModel& model_;
  int point_;
  double target_x_, target_y_;
};

// The Gaussian shape prior of a MAP fit: r_j = sigma * b_j / sqrt(lambda_j). With point residuals
// in pixels, sigma is the point noise (px) at which the prior weighs as much as the image evidence.
class PriorResidual : public ceres::CostFunction {
 public:
  PriorResidual(const ShapeModel& model, double sigma) : model_(model), sigma_(sigma) {
    set_num_residuals(model.n_modes());
    mutable_parameter_block_sizes()->push_back(model.n_modes());
  }

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const int t = model_.n_modes();
    for (int j = 0; j < t; ++j) {
      const double w = sigma_ / std::sqrt(std::max(model_.eigenvalues(j), 1e-300));
      residuals[j] = w * params[0][j];
      if (jacobians && jacobians[0]) {
        for (int k = 0; k < t; ++k) jacobians[0][j * t + k] = j == k ? w : 0.0;
      }
    }
    return true;
  }

 private:
  const ShapeModel& model_;
  double sigma_;
};

}  // namespace

void fit_shape_robust(const ShapeModel& model, const Shape& target, const Eigen::VectorXd& limits,
                      double huber_scale, Similarity& pose, Eigen::VectorXd& b, int max_iterations,
                      double prior_px) {
  if (target.size() != model.n_points()) {
    throw InvalidArgument("fit_shape_robust: target has " + std::to_string(target.size()) +
                          " points, the model " + std::to_string(model.n_points()));
  }
  if (!(huber_scale > 0.0)) throw InvalidArgument("fit_shape_robust: huber_scale must be > 0");
  const int t = model.n_modes();
  if (b.size() != t) b = Eigen::VectorXd::Zero(t);
  double p[4] = {pose.a, pose.b, pose.tx, pose.ty};
  ceres::Problem::Options popts;
  popts.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  popts.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(popts);
  for (int i = 0; i < target.size(); ++i) {
    problem.AddResidualBlock(new PointResidual(model, i, target.x(i), target.y(i)),
                             new ceres::HuberLoss(huber_scale), p, b.data());
  }
  if (prior_px > 0.0)
    problem.AddResidualBlock(new PriorResidual(model, prior_px), nullptr, b.data());
  for (int j = 0; j < t; ++j) {
    if (std::isfinite(limits(j))) {
      b(j) = std::clamp(b(j), -limits(j), limits(j));
      problem.SetParameterLowerBound(b.data(), j, -limits(j));
      problem.SetParameterUpperBound(b.data(), j, limits(j));
    }
  }
  ceres::Solver::Options opts;
  opts.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  opts.max_num_iterations = max_iterations;
  opts.logging_type = ceres::SILENT;
  opts.minimizer_progress_to_stdout = false;
  opts.num_threads = 1;
  opts.function_tolerance = 1e-8;
  ceres::Solver::Summary summary;
  ceres::Solve(opts, &problem, &summary);
  pose = {p[0], p[1], p[2], p[3]};
}

}  // namespace mien::shape
