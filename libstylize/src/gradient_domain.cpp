#include "mien/stylize/gradient_domain.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"

namespace mien::stylize {
namespace {

bool is_constant(const cv::Mat& m) {
  double lo = 0, hi = 0;
  cv::minMaxLoc(m, &lo, &hi);
  return hi - lo <= 1e-12 * std::max(1.0, std::abs(hi));
}

constexpr int kRowPadding = 16;  // floats after each row of the DCT's buffer (solve_dct)

double value_of(const cv::Mat& m) { return double(m.at<float>(0, 0)); }

// Right-hand side b = w^d d + D_x^T (w^x g^x) + D_y^T (w^y g^y), the normal equations' A f = b.
cv::Mat right_hand_side(const Constraints& c) {
  const int h = c.d.rows, w = c.d.cols;
  cv::Mat b = c.wd.mul(c.d);
  for (int y = 0; y < h; ++y) {
    float* br = b.ptr<float>(y);
    const float* gx = c.gx.ptr<float>(y);
    const float* wx = c.wx.ptr<float>(y);
    for (int x = 0; x + 1 < w; ++x) {
      const float v = wx[x] * gx[x];
      br[x] -= v;
      br[x + 1] += v;
    }
    if (y + 1 < h) {
      float* bn = b.ptr<float>(y + 1);
      const float* gy = c.gy.ptr<float>(y);
      const float* wy = c.wy.ptr<float>(y);
      for (int x = 0; x < w; ++x) {
        const float v = wy[x] * gy[x];
        br[x] -= v;
        bn[x] += v;
      }
    }
  }
  return b;
}

// A f for the current weights (double precision accumulators).
void apply_operator(const Constraints& c, const cv::Mat& f, cv::Mat& out) {
  const int h = f.rows, w = f.cols;
  out.create(f.size(), CV_64F);
  for (int y = 0; y < h; ++y) {
    const double* fr = f.ptr<double>(y);
    const double* fu = y > 0 ? f.ptr<double>(y - 1) : nullptr;
    const double* fd = y + 1 < h ? f.ptr<double>(y + 1) : nullptr;
    const float* wd = c.wd.ptr<float>(y);
    const float* wx = c.wx.ptr<float>(y);
    const float* wy = c.wy.ptr<float>(y);
    const float* wyu = y > 0 ? c.wy.ptr<float>(y - 1) : nullptr;
    double* o = out.ptr<double>(y);
    for (int x = 0; x < w; ++x) {
      double v = wd[x] * fr[x];
      if (x + 1 < w) v += wx[x] * (fr[x] - fr[x + 1]);
      if (x > 0) v += wx[x - 1] * (fr[x] - fr[x - 1]);
      if (fd) v += wy[x] * (fr[x] - fd[x]);
      if (fu) v += wyu[x] * (fr[x] - fu[x]);
      o[x] = v;
    }
  }
}

cv::Mat diagonal(const Constraints& c) {
  const int h = c.d.rows, w = c.d.cols;
  cv::Mat diag(c.d.size(), CV_64F);
  for (int y = 0; y < h; ++y) {
    double* o = diag.ptr<double>(y);
    for (int x = 0; x < w; ++x) {
      double v = c.wd.at<float>(y, x);
      if (x + 1 < w) v += c.wx.at<float>(y, x);
      if (x > 0) v += c.wx.at<float>(y, x - 1);
      if (y + 1 < h) v += c.wy.at<float>(y, x);
      if (y > 0) v += c.wy.at<float>(y - 1, x);
      o[x] = v > 0 ? v : 1.0;
    }
  }
  return diag;
}

// cv::dct transforms an even length n through a complex DFT of n / 2, fast where n / 2 has no
// prime factor above 5 (1024: 6.7 us a row; 998, n / 2 = 499 prime: 108 us; 1366: 200 us;
// measured 2026-12-18, one core). Up to kShortLength any length is cheap.
constexpr int kShortLength = 128;

bool fast_dct_length(int n) {
  if (n % 2 == 1) return false;
  if (n <= kShortLength) return true;
  int m = n / 2;
  for (int p : {2, 3, 5})
    while (m % p == 0) m /= p;
  return m == 1;
}

// The length a side of n pixels is solved on: n where cv::dct is fast on it; else its mirror
// image doubled, 2 n, where that is short or no longer than the next choice (both exact: the
// symmetric solution of the doubled problem is the original's); else n plus a mirrored pad of at
// least `reach` pixels, up to a fast length (close, not exact: below).
int solve_length(int n, double reach) {
  if (fast_dct_length(n)) return n;
  const int doubled = 2 * n;
  if (doubled <= kShortLength) return doubled;
  const int needed = reach < n ? n + int(std::ceil(reach)) : doubled;
  return std::min(doubled, 2 * cv::getOptimalDFTSize((needed + 1) / 2));
}

// Screened Poisson in the DCT-II basis (Neumann boundary), on a padded size that cv::dct is fast
// on. The pad is the right-hand side's mirror image: the problem on n + p pixels is then the
// doubled problem (whose symmetric solution is exact) cut at n + p, and the cut's boundary
// reaches back into the image as exp(-p sqrt(w^d / w)), the screened Poisson equation's Green's
// function. `reach` p = 5 sqrt(w / w^d) keeps that below e^-5 = 0.7% of the step at the cut
// (tests/unit/stylize/test_gradient_domain.cpp measures it against a dense solve); without a
// data term there is no decay and only the exact lengths are used.
cv::Mat solve_dct(const Constraints& c) {
  const double wd = value_of(c.wd), wx = value_of(c.wx), wy = value_of(c.wy);
  cv::Mat b = right_hand_side(c);
  const int h0 = b.rows, w0 = b.cols;
  const double unbounded = 1e18;
  const double reach_x = wd > 0 ? 5.0 * std::sqrt(wx / wd) : unbounded;
  const double reach_y = wd > 0 ? 5.0 * std::sqrt(wy / wd) : unbounded;
  const int w1 = solve_length(w0, reach_x), h1 = solve_length(h0, reach_y);
  if (w1 > w0 || h1 > h0) {
    // BORDER_REFLECT repeats the edge pixel (... c b a | a b c ...): the mirror image about the
    // border line, as the doubled problem is.
    cv::Mat reflected;
    cv::copyMakeBorder(b, reflected, 0, h1 - h0, 0, w1 - w0, cv::BORDER_REFLECT);
    b = reflected;
  }
  // Single precision: the transform's relative error (~1e-6) is far below 8-bit output steps.
  // Its rows are 16 floats longer than the image's: cv::dct's column pass reads one float per row,
  // and rows a power of two apart (4 KiB for 1024 px) fall into the same cache sets: 23 ms a
  // transform of 1024 x 1024, against 8.4 ms padded (2026-12-17, one core).
  const int h = b.rows, w = b.cols;
  cv::Mat padded(h, w + kRowPadding, CV_32F);
  cv::Mat spectrum = padded(cv::Rect(0, 0, w, h));
  b.copyTo(spectrum);
  b.release();
  cv::dct(spectrum, spectrum);  // 2D, or 1D for a single row
  std::vector<double> lx(w), ly(h);
  for (int k = 0; k < w; ++k) lx[k] = wx * (2.0 - 2.0 * std::cos(CV_PI * k / w));
  for (int k = 0; k < h; ++k) ly[k] = wy * (2.0 - 2.0 * std::cos(CV_PI * k / h));
  double mean_d = 0;
  if (wd <= 0) mean_d = cv::mean(c.d)[0];
  for (int y = 0; y < h; ++y) {
    float* s = spectrum.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const double eig = wd + lx[x] + ly[y];
      // With w^d = 0 the constant is free: keep the mean of d (orthonormal DC = mean * sqrt(N)).
      s[x] = float(eig > 1e-15 ? s[x] / eig : mean_d * std::sqrt(double(w) * h));
    }
  }
  cv::idct(spectrum, spectrum);
  return spectrum(cv::Rect(0, 0, w0, h0)).clone();
}

double dot(const cv::Mat& a, const cv::Mat& b) { return a.dot(b); }

cv::Mat solve_pcg(const Constraints& c, const SolverOptions& o, SolveReport& rep,
                  const cv::Mat& initial) {
  cv::Mat b;
  right_hand_side(c).convertTo(b, CV_64F);
  cv::Mat f;
  (initial.empty() ? c.d : initial).convertTo(f, CV_64F);
  const cv::Mat inv_diag = 1.0 / diagonal(c);
  cv::Mat af, r, z, p, ap;
  apply_operator(c, f, af);
  r = b - af;
  z = r.mul(inv_diag);
  p = z.clone();
  double rz = dot(r, z);
  const double b_norm = std::max(1e-30, std::sqrt(dot(b, b)));
  auto record = [&] {
    if (o.record_energy) rep.energy.push_back(energy(c, f));
  };
  record();
  rep.relative_residual = std::sqrt(dot(r, r)) / b_norm;
  rep.converged = rep.relative_residual <= o.tolerance;
  while (!rep.converged && rep.iterations < o.max_iterations) {
    apply_operator(c, p, ap);
    const double pap = dot(p, ap);
    if (!(pap > 0)) break;  // A is singular along p (no data weight): nothing more to gain
    const double alpha = rz / pap;
    f += alpha * p;
    r -= alpha * ap;
    ++rep.iterations;
    record();
    rep.relative_residual = std::sqrt(dot(r, r)) / b_norm;
    if (rep.relative_residual <= o.tolerance) {
      rep.converged = true;
      break;
    }
    z = r.mul(inv_diag);
    const double rz_next = dot(r, z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  cv::Mat out;
  f.convertTo(out, CV_32F);
  return out;
}

}  // namespace

void SolverOptions::validate() const {
  check(tolerance > 0 && tolerance < 1, "SolverOptions", "tolerance", tolerance, "(0, 1)");
  if (max_iterations < 1) throw InvalidArgument("SolverOptions: max_iterations must be >= 1");
}

void Constraints::validate() const {
  if (d.empty() || d.type() != CV_32F) throw InvalidArgument("Constraints: d must be CV_32F");
  for (const cv::Mat* m : {&gx, &gy, &wd, &wx, &wy}) {
    if (m->size() != d.size() || m->type() != CV_32F)
      throw InvalidArgument("Constraints: every image must be CV_32F and of d's size");
  }
  for (const cv::Mat* m : {&wd, &wx, &wy}) {
    double lo = 0;
    cv::minMaxLoc(*m, &lo, nullptr);
    if (lo < 0) throw InvalidArgument("Constraints: weights must be >= 0");
  }
}

bool Constraints::constant_weights() const {
  return is_constant(wd) && is_constant(wx) && is_constant(wy);
}

void forward_differences(const cv::Mat& f, cv::Mat& fx, cv::Mat& fy) {
  fx = cv::Mat::zeros(f.size(), CV_32F);
  fy = cv::Mat::zeros(f.size(), CV_32F);
  if (f.cols > 1) {
    cv::subtract(f.colRange(1, f.cols), f.colRange(0, f.cols - 1), fx.colRange(0, f.cols - 1));
  }
  if (f.rows > 1) {
    cv::subtract(f.rowRange(1, f.rows), f.rowRange(0, f.rows - 1), fy.rowRange(0, f.rows - 1));
  }
}

double energy(const Constraints& c, const cv::Mat& f) {
  // In double precision, so that the monotone decrease of PCG can be seen step by step.
  auto as_double = [](const cv::Mat& m) {
    cv::Mat d;
    m.convertTo(d, CV_64F);
    return d;
  };
  const cv::Mat f64 = as_double(f);
  const int h = f.rows, w = f.cols;
  cv::Mat ed = f64 - as_double(c.d);
  cv::Mat ex = cv::Mat::zeros(f.size(), CV_64F), ey = cv::Mat::zeros(f.size(), CV_64F);
  // The differences leaving the image do not exist: they stay 0.
  if (w > 1) {
    cv::subtract(f64.colRange(1, w), f64.colRange(0, w - 1), ex.colRange(0, w - 1));
    ex.colRange(0, w - 1) -= as_double(c.gx).colRange(0, w - 1);
  }
  if (h > 1) {
    cv::subtract(f64.rowRange(1, h), f64.rowRange(0, h - 1), ey.rowRange(0, h - 1));
    ey.rowRange(0, h - 1) -= as_double(c.gy).rowRange(0, h - 1);
  }
  return as_double(c.wd).dot(ed.mul(ed)) + as_double(c.wx).dot(ex.mul(ex)) +
         as_double(c.wy).dot(ey.mul(ey));
}

cv::Mat solve(const Constraints& c, const SolverOptions& options, SolveReport* report,
              const cv::Mat& initial) {
  c.validate();
  options.validate();
  SolveReport local;
  SolveReport& rep = report ? *report : local;
  rep = SolveReport{};
  SolverKind kind = options.kind;
  if (kind == SolverKind::kAuto) kind = c.constant_weights() ? SolverKind::kDct : SolverKind::kPcg;
  if (kind == SolverKind::kDct && !c.constant_weights())
    throw InvalidArgument("solve: the DCT solver needs constant weights; use pcg");
  rep.used = kind;
  if (kind == SolverKind::kDct) return solve_dct(c);
  return solve_pcg(c, options, rep, initial);
}

}  // namespace mien::stylize
