#include "mien/shape/fit.hpp"

#include <cmath>
#include <limits>

#include "mien/error.hpp"
#include "mien/shape/working_frame.hpp"

namespace mien::shape {

const char* to_string(ShapeFitMethod m) {
  return m == ShapeFitMethod::kRobust ? "robust" : "classic";
}

ShapeFitMethod shape_fit_method_from_string(const std::string& s) {
  if (s == "robust") return ShapeFitMethod::kRobust;
  if (s == "classic") return ShapeFitMethod::kClassic;
  throw InvalidArgument("shape fit method: unknown value '" + s + "' (robust, classic)");
}

const char* to_string(FitStatus s) {
  return s == FitStatus::kConverged ? "converged" : "max_iterations";
}

void FitOptions::validate() const {
  auto bad = [](const std::string& what, double v) {
    throw InvalidArgument("FitOptions: " + what + " out of range: " + std::to_string(v));
  };
  if (max_iterations < 1 || max_iterations > 1000) bad("max_iterations (1..1000)", max_iterations);
  if (!(tolerance_px > 0.0)) bad("tolerance_px (> 0)", tolerance_px);
  if (!(k_sigma > 0.0)) bad("k_sigma (> 0)", k_sigma);
  if (!(huber_px > 0.0)) bad("huber_px (> 0)", huber_px);
  if (search_half_length < 0 || search_half_length > 30)
    bad("search_half_length (0..30)", search_half_length);
  if (levels < 0 || levels > 6) bad("levels (0..6)", levels);
}

Shape initial_shape(const AsmModel& model, const cv::Rect2d& box, BoxSource source) {
  const BoxMapping& m = model.mapping(source);
  if (!m.valid()) {
    throw InvalidArgument(std::string("initial_shape: the model has no ") +
                          (source == BoxSource::kDetector ? "detector" : "points") +
                          " box mapping (no training face was matched)");
  }
  return place_in_box(m, box);
}

namespace {

// Best offset for every point: the paper's fitting step 2 (along the normal for kNormal
// profiles, over a square of offsets for kPatch descriptors).
Shape suggest_points(const ProfileModel& pm, int level, const cv::Mat& image,
                     const GradientImage* gradients, const Shape& x, const Scheme& scheme, int m) {
  const int k = pm.options.half_length;
  Shape y(x.size());
  if (pm.options.kind == ProfileKind::kPatch) {
    Eigen::VectorXd g(pm.options.descriptor_length());
    for (int i = 0; i < x.size(); ++i) {
      const PointProfileModel& model = pm.models[level][i];
      const int cx = int(std::lround(x.x(i))), cy = int(std::lround(x.y(i)));
      double best = std::numeric_limits<double>::infinity();
      int bx = 0, by = 0;
      for (int dy = -m; dy <= m; ++dy) {
        for (int dx = -m; dx <= m; ++dx) {
          patch_descriptor(*gradients, cx + dx, cy + dy, k, g.data());
          const double d = model.mahalanobis(g);
          if (d < best) best = d, bx = dx, by = dy;
        }
      }
      y.set(i, cx + bx, cy + by);
    }
    return y;
  }
  const std::vector<cv::Point2d> normals = contour_normals(x, scheme);
  Eigen::MatrixXd profiles;
  Eigen::VectorXd g;
  for (int i = 0; i < x.size(); ++i) {
    sample_profiles(image, x.point(i), normals[i], k, m, profiles);
    const PointProfileModel& model = pm.models[level][i];
    double best = std::numeric_limits<double>::infinity();
    int best_c = 0;
    for (int c = 0; c < profiles.rows(); ++c) {
      g = profiles.row(c).transpose();
      const double d = model.mahalanobis(g);
      if (d < best) {
        best = d;
        best_c = c - m;
      }
    }
    y.set(i, x.x(i) + best_c * normals[i].x, x.y(i) + best_c * normals[i].y);
  }
  return y;
}

// Each search iteration moves the points a little: a few warm-started Gauss-Newton steps suffice.
constexpr int kRobustIterations = 5;

Similarity scaled(const Similarity& s, double f) { return {s.a * f, s.b * f, s.tx * f, s.ty * f}; }

}  // namespace

FitResult fit(const AsmModel& model, const cv::Mat& gray, const Shape& start,
              const FitOptions& options) {
  options.validate();
  if (start.size() != model.n_points()) {
    throw InvalidArgument("fit: start shape has " + std::to_string(start.size()) +
                          " points, the model " + std::to_string(model.n_points()));
  }
  if (!start.all_finite()) throw InvalidArgument("fit: start shape has non-finite points");
  const ProfileModel& pm = model.profiles;
  const ShapeModel& sm = model.shape_model;
  const WorkingFrame frame = make_working_frame(gray, start, pm.options.face_rms_px);
  const int levels = options.levels > 0 ? std::min(options.levels, pm.n_levels()) : pm.n_levels();
  const std::vector<cv::Mat> pyr = build_pyramid(frame.image, levels);
  const int m =
      options.search_half_length > 0 ? options.search_half_length : pm.options.search_half_length;
  const Eigen::VectorXd limits = sm.bounds(options.bound, options.k_sigma);

  const int top = levels - 1;
  const Shape start_top(Points(frame.to_working(start).points() / double(1 << top)));
  ClassicFit init = fit_shape_classic(sm, start_top, limits);
  Similarity pose = init.pose;
  Eigen::VectorXd b = init.b;
  Shape x = pose.apply(sm.reconstruct(b));

  FitResult r;
  double move = 0.0;
  bool converged = false;
  for (int level = top; level >= 0; --level) {
    if (level != top) {
      pose = scaled(pose, 2.0);
      x = pose.apply(sm.reconstruct(b));
    }
    GradientImage gradients;
    if (pm.options.kind == ProfileKind::kPatch) gradients = gradient_image(pyr[level]);
    int it = 0;
    converged = false;
    while (it < options.max_iterations) {
      ++it;
      const Shape y = suggest_points(pm, level, pyr[level], &gradients, x, model.scheme, m);
      if (options.method == ShapeFitMethod::kClassic) {
        const ClassicFit c = fit_shape_classic(sm, y, limits);
        pose = c.pose;
        b = c.b;
      } else {
        fit_shape_robust(sm, y, limits, options.huber_px, pose, b, kRobustIterations);
      }
      const Shape next = pose.apply(sm.reconstruct(b));
      move = mean_point_distance(next, x) * (1 << level);
      x = next;
      if (move / (1 << level) < options.tolerance_px) {
        converged = true;
        break;
      }
    }
    r.level_iterations.push_back(it);
    r.iterations += it;
  }
  r.shape = frame.to_image(x);
  r.b = b;
  r.mean_move_px = move / frame.scale;
  r.status = converged ? FitStatus::kConverged : FitStatus::kMaxIterations;
  return r;
}

}  // namespace mien::shape
