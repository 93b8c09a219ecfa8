// The sufficient statistics of the profile models: for every level and point, the number of
// descriptors, their sum and the sums of their products. They are exact sums (ExactSum), so that
// the statistics of the parts of a training set (threads, shards on other machines) add up to
// those of the whole set bit for bit, in any order. Thread-safety: a value type.
#pragma once

#include <vector>

#include "mien/core/exact_sum.hpp"
#include "mien/shape/profile.hpp"

namespace mien::shape {

struct ProfileStatistics {
  int levels = 0, points = 0, length = 0;
  bool full = false;    // products of every pair i <= j (Covariance::kFull), else squares only
  long long count = 0;  // descriptors per point and level (one per copy of every sample)
  std::vector<ExactSum> sums;      // [level][point][i]
  std::vector<ExactSum> products;  // [level][point][pair]

  ProfileStatistics() = default;
  // Empty statistics for `points` points sampled with `options`.
  ProfileStatistics(const ProfileOptions& options, int points);
  int n_products() const { return full ? length * (length + 1) / 2 : length; }
  // One copy's descriptors: descriptors[level] is points x length. Throws InvalidArgument for
  // other sizes or a value beyond ExactSum's range.
  void add(const std::vector<Eigen::MatrixXd>& descriptors);
  // Throws InvalidArgument if `other` was made for other sizes.
  ProfileStatistics& operator+=(const ProfileStatistics& other);
  bool operator==(const ProfileStatistics& other) const;
};

// The Gaussian models from the statistics (the covariance regularised as options.regularisation
// says). Throws InvalidArgument for fewer than 2 descriptors or statistics of other sizes.
ProfileModel build_profile_model(const ProfileStatistics& statistics,
                                 const ProfileOptions& options);

}  // namespace mien::shape
