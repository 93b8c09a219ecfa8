#include <gtest/gtest.h>

#include "mien/shape/procrustes.hpp"
#include "mien/shape/shape_model.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

// Shapes in the model frame drawn from two known orthonormal modes with standard deviations
// 3 and 1 (times 0.01), plus isotropic noise of 1e-4.
struct KnownModes {
  Eigen::VectorXd mean;
  Eigen::MatrixXd modes;  // 2n x 2
  std::vector<Shape> shapes;
};

KnownModes make_known_modes(int n, int count, unsigned seed) {
  KnownModes k;
  k.mean = normalise_shape(mien::test::ellipse(n, 0, 0, 2, 1)).as_vector();
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd raw = Eigen::MatrixXd::Zero(2 * n, 2);
  for (int i = 0; i < n; ++i) {
    raw(2 * i, 0) = std::cos(0.3 * i);      // a smooth x deformation
    raw(2 * i + 1, 1) = std::sin(0.5 * i);  // a smooth y deformation
  }
  // Keep the modes orthogonal to the mean and to each other (Gram-Schmidt).
  for (int j = 0; j < 2; ++j) {
    raw.col(j) -= raw.col(j).dot(k.mean) * k.mean;
    for (int i = 0; i < j; ++i) raw.col(j) -= raw.col(j).dot(raw.col(i)) * raw.col(i);
    raw.col(j).normalize();
  }
  k.modes = raw;
  for (int s = 0; s < count; ++s) {
    // Two statements: the order of two draws in one expression is unspecified (gcc and clang
    // differ, and so did the shapes).
    const double a = g(rng);
    const double b = g(rng);
    Eigen::VectorXd x = k.mean + k.modes.col(0) * 0.03 * b + k.modes.col(1) * 0.01 * a;
    for (int d = 0; d < x.size(); ++d) x(d) += 1e-4 * g(rng);
    k.shapes.push_back(Shape::from_vector(x));
  }
  return k;
}

}  // namespace

TEST(ShapeModel, RecoversKnownModesAndVariances) {
  const KnownModes k = make_known_modes(30, 400, 5);
  const ProcrustesResult gpa = generalised_procrustes(k.shapes);
  ShapeModelOptions opt;
  opt.tangent_projection = false;
  const ShapeModel m = build_shape_model(gpa.aligned, gpa.mean, opt);
  ASSERT_GE(m.n_modes(), 2);
  // Variances 9e-4 and 1e-4, up to sampling error (400 draws: about 7% relative).
  EXPECT_NEAR(m.eigenvalues(0), 9e-4, 1.5e-4);
  EXPECT_NEAR(m.eigenvalues(1), 1e-4, 2e-5);
  // Modes agree up to sign once the mean is aligned back onto the generating mean.
  const Shape mean_gen = Shape::from_vector(k.mean);
  const Similarity back = align_similarity(gpa.mean, mean_gen);
  for (int j = 0; j < 2; ++j) {
    Shape mode_shape = Shape::from_vector(m.modes.col(j));
    Similarity rot = back;
    rot.tx = rot.ty = 0.0;
    const Eigen::VectorXd v = rot.apply(mode_shape).as_vector().normalized();
    EXPECT_GT(std::abs(v.dot(k.modes.col(j))), 0.98) << "mode " << j;
  }
}

TEST(ShapeModel, NinetyEightPercentRulePicksSmallestT) {
  const KnownModes k = make_known_modes(30, 400, 9);
  const ProcrustesResult gpa = generalised_procrustes(k.shapes);
  ShapeModelOptions opt;
  opt.variance_kept = 0.98;  // modes 1+2 hold about 99.9% of the variance; mode 1 alone about 90%
  const ShapeModel m98 = build_shape_model(gpa.aligned, gpa.mean, opt);
  EXPECT_EQ(m98.n_modes(), 2);
  EXPECT_GE(m98.variance_explained(), 0.98);
  opt.variance_kept = 0.80;
  EXPECT_EQ(build_shape_model(gpa.aligned, gpa.mean, opt).n_modes(), 1);
  opt.variance_kept = 1.5;
  EXPECT_THROW(build_shape_model(gpa.aligned, gpa.mean, opt), mien::InvalidArgument);
}

// Truncating a model to less variance is training at that variance, without training again.
TEST(ShapeModel, KeepVarianceIsTrainingWithLess) {
  const KnownModes k = make_known_modes(30, 400, 9);
  const ProcrustesResult gpa = generalised_procrustes(k.shapes);
  ShapeModelOptions opt;
  opt.variance_kept = 0.999999;
  const ShapeModel full = build_shape_model(gpa.aligned, gpa.mean, opt);
  ASSERT_GT(full.n_modes(), 2);
  for (double v : {0.8, 0.95, 0.98, 0.99999}) {
    opt.variance_kept = v;
    const ShapeModel trained = build_shape_model(gpa.aligned, gpa.mean, opt);
    const ShapeModel kept = keep_variance(full, v);
    ASSERT_EQ(kept.n_modes(), trained.n_modes()) << v;
    EXPECT_LT((kept.eigenvalues - trained.eigenvalues).cwiseAbs().maxCoeff(), 1e-15) << v;
    EXPECT_DOUBLE_EQ(kept.total_variance, full.total_variance);
  }
  const ShapeModel one = keep_variance(full, 0.8);
  EXPECT_EQ(one.n_modes(), 1);
  EXPECT_THROW(keep_variance(one, 0.98), mien::InvalidArgument);  // dropped modes do not return
  EXPECT_THROW(keep_variance(full, 0.0), mien::InvalidArgument);
}

TEST(ShapeModel, BoundRules) {
  ShapeModel m;
  m.mean = Eigen::VectorXd::Zero(6);
  m.modes = Eigen::MatrixXd::Identity(6, 2);
  m.eigenvalues = Eigen::Vector2d(4.0, 0.25);
  EXPECT_DOUBLE_EQ(m.bounds(BoundRule::kThreeSigma)(0), 6.0);
  EXPECT_DOUBLE_EQ(m.bounds(BoundRule::kThreeSigma)(1), 1.5);
  EXPECT_DOUBLE_EQ(m.bounds(BoundRule::kPaperPrinted)(0), std::sqrt(3.0) * 4.0);
  EXPECT_TRUE(std::isinf(m.bounds(BoundRule::kNone)(1)));
  EXPECT_EQ(bound_rule_from_string("paper"), BoundRule::kPaperPrinted);
  EXPECT_THROW(bound_rule_from_string("loose"), mien::InvalidArgument);
}
