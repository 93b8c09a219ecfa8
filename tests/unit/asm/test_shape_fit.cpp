#include <gtest/gtest.h>

#include "mien/shape/fit.hpp"
#include "mien/shape/procrustes.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

// A model with two modes: widen/narrow (x) and stretch (y) of an ellipse of 32 points.
ShapeModel ellipse_model() {
  std::vector<Shape> shapes;
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    shapes.push_back(mien::test::ellipse(32, 0, 0, 10 + g(rng), 6 + 0.5 * g(rng)));
  }
  const ProcrustesResult gpa = generalised_procrustes(shapes);
  ShapeModelOptions o;
  o.variance_kept = 0.999;
  return build_shape_model(gpa.aligned, gpa.mean, o);
}

Shape model_shape(const ShapeModel& m, const Similarity& pose, const Eigen::VectorXd& b) {
  return pose.apply(m.reconstruct(b));
}

}  // namespace

TEST(ShapeFit, ClassicRecoversPoseAndShape) {
  const ShapeModel m = ellipse_model();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m.n_modes());
  b(0) = 1.5 * std::sqrt(m.eigenvalues(0));
  const Similarity pose = Similarity::from_scale_rotation(120.0, 0.3, 200.0, 150.0);
  const Shape target = model_shape(m, pose, b);
  const ClassicFit f = fit_shape_classic(m, target, m.bounds(BoundRule::kThreeSigma));
  EXPECT_LT(mean_point_distance(model_shape(m, f.pose, f.b), target), 1e-3);
}

TEST(ShapeFit, RobustRespectsTheBounds) {
  const ShapeModel m = ellipse_model();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m.n_modes());
  b(0) = 6.0 * std::sqrt(m.eigenvalues(0));  // twice the 3-sigma limit
  const Shape target = model_shape(m, Similarity::from_scale_rotation(100, 0, 50, 50), b);
  const Eigen::VectorXd limits = m.bounds(BoundRule::kThreeSigma);
  Similarity pose = align_similarity(m.mean_shape(), target);
  Eigen::VectorXd est;
  fit_shape_robust(m, target, limits, 2.0, pose, est);
  for (int j = 0; j < m.n_modes(); ++j) EXPECT_LE(std::abs(est(j)), limits(j) * (1 + 1e-9));
  EXPECT_NEAR(est(0), limits(0), 1e-6 + 1e-3 * limits(0));
}

TEST(ShapeFit, RobustIgnoresOutliersThatDragTheClassicFit) {
  const ShapeModel m = ellipse_model();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m.n_modes());
  b(0) = std::sqrt(m.eigenvalues(0));
  const Similarity pose = Similarity::from_scale_rotation(100, 0.1, 300, 200);
  const Shape truth = model_shape(m, pose, b);
  Shape target = truth;
  for (int i : {2, 3, 4, 5}) target.set(i, target.x(i) + 40.0, target.y(i) - 30.0);  // bad matches
  const Eigen::VectorXd limits = m.bounds(BoundRule::kThreeSigma);
  const ClassicFit c = fit_shape_classic(m, target, limits);
  Similarity rp = c.pose;
  Eigen::VectorXd rb = c.b;
  fit_shape_robust(m, target, limits, 1.0, rp, rb, 50);
  const double classic_error = mean_point_distance(model_shape(m, c.pose, c.b), truth);
  const double robust_error = mean_point_distance(model_shape(m, rp, rb), truth);
  EXPECT_GT(classic_error, 3.0);
  EXPECT_LT(robust_error, 0.5);
  EXPECT_LT(robust_error, classic_error / 5);
}

TEST(ShapeFit, RejectsWrongSizes) {
  const ShapeModel m = ellipse_model();
  Similarity p;
  Eigen::VectorXd b;
  EXPECT_THROW(fit_shape_robust(m, Shape(5), m.bounds(BoundRule::kThreeSigma), 1.0, p, b),
               mien::InvalidArgument);
  EXPECT_THROW(fit_shape_classic(m, Shape(5), m.bounds(BoundRule::kThreeSigma)),
               mien::InvalidArgument);
}
