// The gradient-domain framework of GradientShop (Bhat et al. 2010), eq 12-13 of the paper: a
// filter turns its input into constraints [d, g, w], and f minimises
//   E(f) = sum_p w^d (f - d)^2 + w^x (f_x - g^x)^2 + w^y (f_y - g^y)^2
// with forward differences f_x(x, y) = f(x+1, y) - f(x, y) (and f_y likewise); the differences
// leaving the image do not exist (Neumann boundary).
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mien/core/enum_names.hpp"

namespace mien::stylize {

// One channel's constraints; every Mat is CV_32F of one size. gx's last column and gy's last row
// are not used. Weights are >= 0.
struct Constraints {
  cv::Mat d, gx, gy;
  cv::Mat wd, wx, wy;
  void validate() const;  // throws InvalidArgument
  // True when each weight image is one value everywhere (the DCT solver applies).
  bool constant_weights() const;
};

enum class SolverKind {
  kAuto,  // DCT when the weights are constant, else PCG
  kDct,   // exact screened Poisson solve in the DCT basis, O(N log N); constant weights only
  kPcg,   // preconditioned (Jacobi) conjugate gradients, matrix-free; any weights
};
inline constexpr EnumNames<SolverKind, 3> kSolverKindNames{
    {{SolverKind::kAuto, "auto"}, {SolverKind::kDct, "dct"}, {SolverKind::kPcg, "pcg"}}};
MIEN_ENUM_FUNCTIONS(SolverKind, kSolverKindNames, solver_kind_from_string, "solver")

struct SolverOptions {
  SolverKind kind = SolverKind::kAuto;
  double tolerance = 1e-5;  // PCG: stop at ||r|| <= tolerance * ||b||
  int max_iterations = 2000;
  bool record_energy = false;  // PCG: E(f) after every iteration
  void validate() const;
};

struct SolveReport {
  SolverKind used = SolverKind::kDct;
  bool converged = true;
  int iterations = 0;
  double relative_residual = 0.0;
  std::vector<double> energy;  // PCG with record_energy: E after 0, 1, ... iterations
};

// Minimises E. `initial` (optional, CV_32F) warm-starts PCG; by default it starts from d.
cv::Mat solve(const Constraints& c, const SolverOptions& options, SolveReport* report = nullptr,
              const cv::Mat& initial = cv::Mat());

// E(f) of eq 13, in double precision; f is CV_32F or CV_64F.
double energy(const Constraints& c, const cv::Mat& f);

// Forward differences of `f` (CV_32F), zero in the last column / row.
void forward_differences(const cv::Mat& f, cv::Mat& fx, cv::Mat& fy);

}  // namespace mien::stylize
