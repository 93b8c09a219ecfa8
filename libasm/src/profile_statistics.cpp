#include "mien/shape/profile_statistics.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <string>

#include "mien/core/error.hpp"

namespace mien::shape {
namespace {

// The Gaussian of one point's descriptors from their count n, sums s and products p: mean s/n,
// covariance (p - s s^T / n) / (n - 1), its diagonal raised by `regularisation` times the mean
// variance (and 1e-12, so that it is never singular).
PointProfileModel point_model(long long n, const ExactSum* s, const ExactSum* p, int len, bool full,
                              double regularisation) {
  Eigen::VectorXd sum(len);
  for (int i = 0; i < len; ++i) sum(i) = s[i].value();
  PointProfileModel m;
  m.mean = sum / double(n);
  const double dof = double(n - 1);
  if (!full) {
    Eigen::VectorXd var(len);
    // max(0, .): a constant value's variance may round below zero.
    for (int i = 0; i < len; ++i) var(i) = std::max(0.0, (p[i].value() - sum(i) * m.mean(i)) / dof);
    var.array() += regularisation * var.mean() + 1e-12;
    m.inverse_cov = var.cwiseInverse();
    return m;
  }
  Eigen::MatrixXd cov(len, len);
  int pair = 0;
  for (int i = 0; i < len; ++i)
    for (int j = i; j < len; ++j, ++pair)
      cov(i, j) = cov(j, i) = (p[pair].value() - sum(i) * m.mean(j)) / dof;
  const double mean_var = cov.trace() / len;
  cov.diagonal().array() += regularisation * mean_var + 1e-12;
  m.inverse_cov = cov.ldlt().solve(Eigen::MatrixXd::Identity(len, len));
  return m;
}

}  // namespace

ProfileStatistics::ProfileStatistics(const ProfileOptions& options, int n_points)
    : levels(options.levels),
      points(n_points),
      length(options.descriptor_length()),
      full(descriptor(options.kind).covariance == Covariance::kFull) {
  sums.resize(size_t(levels) * points * length);
  products.resize(size_t(levels) * points * n_products());
}

void ProfileStatistics::add(const std::vector<Eigen::MatrixXd>& descriptors) {
  if (int(descriptors.size()) != levels)
    throw InvalidArgument("ProfileStatistics: descriptors of " +
                          std::to_string(descriptors.size()) + " levels, expected " +
                          std::to_string(levels));
  const int np = n_products();
  for (int l = 0; l < levels; ++l) {
    const Eigen::MatrixXd& rows = descriptors[l];
    if (rows.rows() != points || rows.cols() != length)
      throw InvalidArgument("ProfileStatistics: descriptors of the wrong size at level " +
                            std::to_string(l));
    for (int p = 0; p < points; ++p) {
      ExactSum* s = &sums[(size_t(l) * points + p) * length];
      ExactSum* q = &products[(size_t(l) * points + p) * np];
      int pair = 0;
      for (int i = 0; i < length; ++i) {
        s[i].add(rows(p, i));
        if (!full) {
          q[i].add(rows(p, i) * rows(p, i));
          continue;
        }
        for (int j = i; j < length; ++j) q[pair++].add(rows(p, i) * rows(p, j));
      }
    }
  }
  ++count;
}

ProfileStatistics& ProfileStatistics::operator+=(const ProfileStatistics& other) {
  if (other.levels != levels || other.points != points || other.length != length ||
      other.full != full)
    throw InvalidArgument("ProfileStatistics: cannot add statistics of other sizes");
  for (size_t i = 0; i < sums.size(); ++i) sums[i] += other.sums[i];
  for (size_t i = 0; i < products.size(); ++i) products[i] += other.products[i];
  count += other.count;
  return *this;
}

bool ProfileStatistics::operator==(const ProfileStatistics& o) const {
  return levels == o.levels && points == o.points && length == o.length && full == o.full &&
         count == o.count && sums == o.sums && products == o.products;
}

ProfileModel build_profile_model(const ProfileStatistics& st, const ProfileOptions& options) {
  options.validate();
  if (st.count < 2 || st.levels != options.levels || st.length != options.descriptor_length() ||
      st.full != (descriptor(options.kind).covariance == Covariance::kFull))
    throw InvalidArgument("build_profile_model: needs >= 2 descriptors of length " +
                          std::to_string(options.descriptor_length()) + " per point, at " +
                          std::to_string(options.levels) + " levels (have " +
                          std::to_string(st.count) + ")");
  ProfileModel pm;
  pm.options = options;
  const int np = st.n_products();
  for (int l = 0; l < st.levels; ++l) {
    std::vector<PointProfileModel> models;
    for (int p = 0; p < st.points; ++p) {
      const size_t at = size_t(l) * st.points + p;
      models.push_back(point_model(st.count, &st.sums[at * st.length], &st.products[at * np],
                                   st.length, st.full, options.regularisation));
    }
    pm.models.push_back(std::move(models));
  }
  return pm;
}

}  // namespace mien::shape
