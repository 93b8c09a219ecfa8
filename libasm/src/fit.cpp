#include "mien/shape/fit.hpp"

#include <cmath>
#include <limits>

#include "mien/core/error.hpp"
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
  if (!(prior_px >= 0.0)) bad("prior_px (>= 0)", prior_px);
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
// profiles, over a square of offsets for the 2D descriptors).
Shape suggest_points(const ProfileModel& pm, int level, const cv::Mat& image,
                     const FeatureImage* features, const Shape& x, const Scheme& scheme, int m) {
  const int k = pm.options.half_length;
  Shape y(x.size());
  if (pm.options.kind != ProfileKind::kNormal) {
    // Single precision and a fused diagonal Mahalanobis distance: the search's inner loop.
    const int len = pm.options.descriptor_length();
    std::vector<float> g(len), mean(len), icov(len);
    for (int i = 0; i < x.size(); ++i) {
      const PointProfileModel& model = pm.models[level][i];
      for (int j = 0; j < len; ++j)
        mean[j] = float(model.mean[j]), icov[j] = float(model.inverse_cov(j, 0));
      const int cx = int(std::lround(x.x(i))), cy = int(std::lround(x.y(i)));
      float best = std::numeric_limits<float>::infinity();
      int bx = 0, by = 0;
      for (int dy = -m; dy <= m; ++dy) {
        for (int dx = -m; dx <= m; ++dx) {
          describe(*features, cx + dx, cy + dy, k, g.data());
          float d = 0.f;
          for (int j = 0; j < len; ++j) {
            const float e = g[j] - mean[j];
            d += e * e * icov[j];
          }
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
  const int levels = options.levels > 0 ? std::min(options.levels, pm.n_levels()) : pm.n_levels();
  const int m =
      options.search_half_length > 0 ? options.search_half_length : pm.options.search_half_length;
  const Eigen::VectorXd limits = sm.bounds(options.bound, options.k_sigma);
  const int top = levels - 1;

  // Each level searches in a frame made from the current estimate: scaled to the model's face
  // size and, for upright models, turned so that the estimated eye line is level.
  Shape estimate = start;  // image coordinates
  WorkingFrame frame;
  Similarity pose;
  Eigen::VectorXd b;
  Shape x;
  FitResult r;
  double move = 0.0;
  bool converged = false;
  for (int level = top; level >= 0; --level) {
    const double roll = pm.options.upright ? eye_roll(estimate, model.scheme) : 0.0;
    frame = make_working_frame(gray, estimate, pm.options.face_rms_px, roll);
    const std::vector<cv::Mat> pyr = build_pyramid(frame.image, level + 1);
    const Shape at_level(Points(frame.to_working(estimate).points() / double(1 << level)));
    if (level == top) {
      const ClassicFit init = fit_shape_classic(sm, at_level, limits);
      pose = init.pose;
      b = init.b;
    } else {
      // Keep b; the pose is the estimate's in the new frame.
      pose = align_similarity(sm.reconstruct(b), at_level);
    }
    x = pose.apply(sm.reconstruct(b));
    FeatureImage features;
    if (pm.options.kind != ProfileKind::kNormal)
      features = feature_image(pm.options.kind, pyr[level], pm.options.half_length);
    int it = 0;
    converged = false;
    while (it < options.max_iterations) {
      ++it;
      const Shape y = suggest_points(pm, level, pyr[level], &features, x, model.scheme, m);
      if (options.method == ShapeFitMethod::kClassic) {
        const ClassicFit c = fit_shape_classic(sm, y, limits);
        pose = c.pose;
        b = c.b;
      } else {
        fit_shape_robust(sm, y, limits, options.huber_px, pose, b, kRobustIterations,
                         options.prior_px);
      }
      const Shape next = pose.apply(sm.reconstruct(b));
      move = mean_point_distance(next, x) * (1 << level);
      x = next;
      if (move / (1 << level) < options.tolerance_px) {
        converged = true;
        break;
      }
    }
    estimate = frame.to_image(Shape(Points(x.points() * double(1 << level))));
    r.level_iterations.push_back(it);
    r.iterations += it;
  }
  r.shape = estimate;
  r.b = b;
  r.mean_move_px = move / frame.scale;
  r.status = converged ? FitStatus::kConverged : FitStatus::kMaxIterations;
  return r;
}

}  // namespace mien::shape
