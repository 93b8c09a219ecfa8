// The gradient-domain solvers (eq 13) against a dense direct solve of the normal equations.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <iostream>
#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"
#include "mien/stylize/gradient_domain.hpp"

using namespace mien::stylize;

namespace {

Constraints random_constraints(cv::Size size, bool constant_weights, uint64 seed) {
  cv::RNG rng(seed);
  Constraints c;
  c.d.create(size, CV_32F);
  c.gx.create(size, CV_32F);
  c.gy.create(size, CV_32F);
  rng.fill(c.d, cv::RNG::UNIFORM, 0.0, 1.0);
  rng.fill(c.gx, cv::RNG::UNIFORM, -0.2, 0.2);
  rng.fill(c.gy, cv::RNG::UNIFORM, -0.2, 0.2);
  if (constant_weights) {
    c.wd = cv::Mat(size, CV_32F, cv::Scalar(0.3));
    c.wx = cv::Mat(size, CV_32F, cv::Scalar(1.0));
    c.wy = cv::Mat(size, CV_32F, cv::Scalar(1.0));
  } else {
    for (cv::Mat* w : {&c.wd, &c.wx, &c.wy}) {
      w->create(size, CV_32F);
      rng.fill(*w, cv::RNG::UNIFORM, 0.05, 2.0);
    }
  }
  return c;
}

// E(f) = sum wd (f-d)^2 + wx (Dx f - gx)^2 + wy (Dy f - gy)^2 minimised densely.
cv::Mat dense_solve(const Constraints& c) {
  const int h = c.d.rows, w = c.d.cols, n = h * w;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  auto id = [w](int y, int x) { return y * w + x; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int p = id(y, x);
      a(p, p) += c.wd.at<float>(y, x);
      b[p] += c.wd.at<float>(y, x) * c.d.at<float>(y, x);
      // Each difference term w (f_q - f_p - g)^2 adds to the normal equations.
      auto term = [&](int q, double wt, double g) {
        a(p, p) += wt, a(q, q) += wt, a(p, q) -= wt, a(q, p) -= wt;
        b[q] += wt * g, b[p] -= wt * g;
      };
      if (x + 1 < w) term(id(y, x + 1), c.wx.at<float>(y, x), c.gx.at<float>(y, x));
      if (y + 1 < h) term(id(y + 1, x), c.wy.at<float>(y, x), c.gy.at<float>(y, x));
    }
  const Eigen::VectorXd f = a.ldlt().solve(b);
  cv::Mat out(c.d.size(), CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.at<float>(y, x) = float(f[id(y, x)]);
  return out;
}

}  // namespace

class SolverSizes : public ::testing::TestWithParam<cv::Size> {};

TEST_P(SolverSizes, DctAndPcgAgreeWithDenseSolve) {
  const Constraints c = random_constraints(GetParam(), true, 1);
  const cv::Mat dense = dense_solve(c);
  SolverOptions dct, pcg;
  dct.kind = SolverKind::kDct;
  pcg.kind = SolverKind::kPcg;
  pcg.tolerance = 1e-8;
  SolveReport rep;
  const cv::Mat a = solve(c, dct, &rep);
  EXPECT_EQ(rep.used, SolverKind::kDct);
  const cv::Mat b = solve(c, pcg, &rep);
  EXPECT_EQ(rep.used, SolverKind::kPcg);
  EXPECT_TRUE(rep.converged);
  // Tolerance: single-precision transforms and accumulation, values of order 1.
  EXPECT_LT(cv::norm(a, dense, cv::NORM_INF), 1e-4);
  EXPECT_LT(cv::norm(b, dense, cv::NORM_INF), 1e-4);
  EXPECT_LT(cv::norm(a, b, cv::NORM_INF), 1e-4);
}

// Even and odd sides: odd ones go through the mirror extension.
INSTANTIATE_TEST_SUITE_P(EvenAndOdd, SolverSizes,
                         ::testing::Values(cv::Size(8, 6), cv::Size(9, 7), cv::Size(6, 11),
                                           cv::Size(1, 9), cv::Size(13, 1)));

// Sides on which cv::dct is slow (longer than 128, n / 2 with a prime factor above 5, doubling
// no better) are solved with a mirrored pad up to a fast length: close to the exact solve, not
// equal. With w^d = 0.3 the pad reaches 5 sqrt(1 / 0.3) = 9.1 px, so the cut's influence in the
// image is at most e^-5 of the solution's range (values of order 1): 166 = 2 x 83 is solved on
// 180 (166 + 10, rounded up to 2 x 90), 134 = 2 x 67 on 144.
TEST(Solver, DctOnAPaddedSideIsCloseToTheDenseSolve) {
  for (const cv::Size size : {cv::Size(166, 5), cv::Size(5, 166), cv::Size(134, 7)}) {
    const Constraints c = random_constraints(size, true, 7);
    SolverOptions dct;
    dct.kind = SolverKind::kDct;
    const cv::Mat dense = dense_solve(c);
    double lo = 0, hi = 0;
    cv::minMaxLoc(dense, &lo, &hi);
    const double error = cv::norm(solve(c, dct), dense, cv::NORM_INF);
    EXPECT_LT(error, std::exp(-5.0) * (hi - lo)) << size;
    std::cout << size << ": largest difference " << error << " over a range of " << hi - lo << "\n";
  }
}

TEST(Solver, PcgWithVaryingWeightsMatchesDenseAndLowersEnergyEveryStep) {
  const Constraints c = random_constraints({10, 9}, false, 2);
  EXPECT_FALSE(c.constant_weights());
  SolverOptions o;  // auto: varying weights choose PCG
  o.tolerance = 1e-9;
  o.record_energy = true;
  SolveReport rep;
  const cv::Mat f = solve(c, o, &rep);
  EXPECT_EQ(rep.used, SolverKind::kPcg);
  EXPECT_TRUE(rep.converged);
  EXPECT_GT(rep.iterations, 1);
  EXPECT_LT(cv::norm(f, dense_solve(c), cv::NORM_INF), 1e-4);
  ASSERT_EQ(int(rep.energy.size()), rep.iterations + 1);
  for (size_t i = 1; i < rep.energy.size(); ++i)
    EXPECT_LE(rep.energy[i], rep.energy[i - 1] * (1 + 1e-12)) << "iteration " << i;
  EXPECT_LT(rep.energy.back(), rep.energy.front());
  SolverOptions dct;
  dct.kind = SolverKind::kDct;
  EXPECT_THROW(solve(c, dct), mien::InvalidArgument);
}

TEST(Solver, GradientsFollowTheTargetsWhereTheirWeightIsLarge) {
  // Targets that are the gradients of a known image h: with w^x, w^y >> w^d the solution's
  // gradients reproduce them although d is unrelated.
  const cv::Size size(24, 20);
  cv::Mat h(size, CV_32F);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      h.at<float>(y, x) = float(std::sin(0.3 * x) + 0.02 * y * y);
  Constraints c;
  forward_differences(h, c.gx, c.gy);
  c.d = cv::Mat(size, CV_32F, cv::Scalar(0.5));
  c.wd = cv::Mat(size, CV_32F, cv::Scalar(1e-4));
  c.wx = cv::Mat(size, CV_32F, cv::Scalar(100.0));
  c.wy = c.wx;
  const cv::Mat f = solve(c, {});
  cv::Mat fx, fy;
  forward_differences(f, fx, fy);
  EXPECT_LT(cv::norm(fx, c.gx, cv::NORM_INF), 1e-3);
  EXPECT_LT(cv::norm(fy, c.gy, cv::NORM_INF), 1e-3);
}

TEST(Solver, NoDataWeightKeepsTheMeanOfD) {
  Constraints c = random_constraints({16, 12}, true, 4);
  c.wd.setTo(0);
  SolverOptions dct;
  dct.kind = SolverKind::kDct;
  const cv::Mat f = solve(c, dct);
  EXPECT_NEAR(cv::mean(f)[0], cv::mean(c.d)[0], 1e-5);
}

TEST(Solver, BadConstraintsAreRejected) {
  Constraints c = random_constraints({8, 8}, true, 5);
  c.wx.at<float>(2, 2) = -1;
  EXPECT_THROW(solve(c, {}), mien::InvalidArgument);
  Constraints d = random_constraints({8, 8}, true, 5);
  d.gy = cv::Mat(4, 4, CV_32F, cv::Scalar(0));
  EXPECT_THROW(solve(d, {}), mien::InvalidArgument);
}
