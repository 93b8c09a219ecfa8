// Profile models from exact sums: the mean and covariance of the descriptors, whatever the split.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "mien/core/error.hpp"
#include "mien/shape/profile_statistics.hpp"

using namespace mien::shape;

namespace {

// `n` copies of random descriptors for `points` points at every level of `o`.
std::vector<std::vector<Eigen::MatrixXd>> random_copies(const ProfileOptions& o, int points, int n,
                                                        unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.3, 0.2);
  std::vector<std::vector<Eigen::MatrixXd>> out(n);
  for (auto& copy : out)
    for (int l = 0; l < o.levels; ++l) {
      Eigen::MatrixXd rows(points, o.descriptor_length());
      for (int i = 0; i < rows.size(); ++i) rows.data()[i] = g(rng);
      copy.push_back(rows);
    }
  return out;
}

// The covariance straight from the rows of one point at one level.
Eigen::MatrixXd direct_covariance(const std::vector<std::vector<Eigen::MatrixXd>>& copies, int l,
                                  int p, Eigen::VectorXd& mean) {
  Eigen::MatrixXd rows(copies.size(), copies[0][l].cols());
  for (size_t c = 0; c < copies.size(); ++c) rows.row(c) = copies[c][l].row(p);
  mean = rows.colwise().mean().transpose();
  const Eigen::MatrixXd centred = rows.rowwise() - mean.transpose();
  return centred.transpose() * centred / double(rows.rows() - 1);
}

TEST(ProfileStatistics, FullModelIsTheRowsMeanAndRegularisedInverseCovariance) {
  ProfileOptions o;
  o.kind = DescriptorKind::kNormal;
  o.half_length = 3;
  o.levels = 2;
  o.regularisation = 0.1;
  const auto copies = random_copies(o, 4, 50, 1);
  ProfileStatistics st(o, 4);
  EXPECT_TRUE(st.full);
  for (const auto& c : copies) st.add(c);
  const ProfileModel m = build_profile_model(st, o);
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov = direct_covariance(copies, 1, 2, mean);
  cov.diagonal().array() += o.regularisation * cov.trace() / cov.rows() + 1e-12;
  EXPECT_LT((m.models[1][2].mean - mean).norm(), 1e-12);
  EXPECT_LT((m.models[1][2].inverse_cov * cov - Eigen::MatrixXd::Identity(7, 7)).norm(), 1e-9);
}

TEST(ProfileStatistics, DiagonalModelHoldsInverseVariances) {
  ProfileOptions o;
  o.kind = DescriptorKind::kHog;
  o.levels = 1;
  o.regularisation = 0.0;
  const auto copies = random_copies(o, 3, 40, 2);
  ProfileStatistics st(o, 3);
  EXPECT_FALSE(st.full);
  for (const auto& c : copies) st.add(c);
  const ProfileModel m = build_profile_model(st, o);
  Eigen::VectorXd mean;
  const Eigen::MatrixXd cov = direct_covariance(copies, 0, 1, mean);
  const Eigen::VectorXd expected = (cov.diagonal().array() + 1e-12).inverse();
  EXPECT_LT((m.models[0][1].inverse_cov - expected).norm() / expected.norm(), 1e-10);
}

TEST(ProfileStatistics, PartsAddUpToTheWholeBitForBit) {
  ProfileOptions o;
  o.kind = DescriptorKind::kPatch;
  o.half_length = 2;
  const auto copies = random_copies(o, 5, 30, 3);
  ProfileStatistics whole(o, 5), a(o, 5), b(o, 5);
  for (size_t i = 0; i < copies.size(); ++i) {
    whole.add(copies[i]);
    (i % 3 ? a : b).add(copies[i]);
  }
  b += a;
  EXPECT_TRUE(b == whole);
  EXPECT_EQ(b.count, 30);
}

TEST(ProfileStatistics, RefusesOtherSizesAndTooFewDescriptors) {
  ProfileOptions o;
  o.levels = 2;
  ProfileStatistics st(o, 4);
  EXPECT_THROW(st.add({Eigen::MatrixXd::Zero(4, o.descriptor_length())}), mien::InvalidArgument);
  EXPECT_THROW(st.add({Eigen::MatrixXd::Zero(4, 3), Eigen::MatrixXd::Zero(4, 3)}),
               mien::InvalidArgument);
  const auto copies = random_copies(o, 4, 1, 4);
  st.add(copies[0]);
  EXPECT_THROW(build_profile_model(st, o), mien::InvalidArgument);  // one descriptor
  ProfileOptions other = o;
  other.levels = 3;
  ProfileStatistics third(other, 4);
  EXPECT_THROW(st += third, mien::InvalidArgument);
}

}  // namespace
