#include "mien/shape/profile.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "mien/core/error.hpp"

namespace mien::shape {

void ProfileOptions::validate() const {
  const char* w = "ProfileOptions";
  check(levels >= 1 && levels <= 6, w, "levels", levels, "1..6");
  check(half_length >= 1 && half_length <= 20, w, "half_length", half_length, "1..20");
  check(search_half_length >= 1 && search_half_length <= 30, w, "search_half_length",
        search_half_length, "1..30");
  check(face_rms_px >= 10.0 && face_rms_px <= 500.0, w, "face_rms_px", face_rms_px, "10..500");
  check(regularisation >= 0.0 && regularisation <= 1e3, w, "regularisation", regularisation,
        "0..1000");
}

namespace {

// The Gaussian of one point's descriptors (rows), its covariance regularised on the diagonal by
// `regularisation` times the mean variance (and 1e-12, so that it is never singular).
PointProfileModel point_model(const Eigen::MatrixXd& rows, Covariance covariance,
                              double regularisation) {
  const int len = int(rows.cols());
  PointProfileModel m;
  m.mean = rows.colwise().mean().transpose();
  const Eigen::MatrixXd centred = rows.rowwise() - m.mean.transpose();
  if (covariance == Covariance::kDiagonal) {
    Eigen::VectorXd var = centred.colwise().squaredNorm().transpose() / double(rows.rows() - 1);
    var.array() += regularisation * var.mean() + 1e-12;
    m.inverse_cov = var.cwiseInverse();
  } else {
    Eigen::MatrixXd cov = centred.transpose() * centred / double(rows.rows() - 1);
    const double mean_var = cov.trace() / len;
    cov.diagonal().array() += regularisation * mean_var + 1e-12;
    m.inverse_cov = cov.ldlt().solve(Eigen::MatrixXd::Identity(len, len));
  }
  return m;
}

}  // namespace

ProfileModel build_profile_model(const std::vector<std::vector<Eigen::MatrixXd>>& samples,
                                 const ProfileOptions& options) {
  options.validate();
  const int len = options.descriptor_length();
  const Covariance covariance = descriptor(options.kind).covariance;
  ProfileModel pm;
  pm.options = options;
  for (const auto& level : samples) {
    std::vector<PointProfileModel> models;
    for (const Eigen::MatrixXd& rows : level) {
      if (rows.rows() < 2 || rows.cols() != len) {
        throw InvalidArgument("build_profile_model: needs >= 2 descriptors of length " +
                              std::to_string(len) + " per point");
      }
      models.push_back(point_model(rows, covariance, options.regularisation));
    }
    pm.models.push_back(std::move(models));
  }
  return pm;
}

}  // namespace mien::shape
