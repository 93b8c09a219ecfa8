#include "mien/shape/fit.hpp"

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>

#include "mien/core/error.hpp"
#include "mien/shape/cascade.hpp"
#include "mien/shape/similarity.hpp"
#include "mien/shape/train.hpp"
#include "mien/shape/working_frame.hpp"

namespace mien::shape {

void FitOptions::validate() const {
  const char* w = "FitOptions";
  check(max_iterations >= 1 && max_iterations <= 1000, w, "max_iterations", max_iterations,
        "1..1000");
  check(tolerance_px > 0.0 && tolerance_px <= 100, w, "tolerance_px", tolerance_px, "(0, 100]");
  check(k_sigma > 0.0 && k_sigma <= 100, w, "k_sigma", k_sigma, "(0, 100]");
  check(huber_px > 0.0 && huber_px <= 1e3, w, "huber_px", huber_px, "(0, 1000]");
  // Finite: an infinite prior once drowned the fit in solver log lines.
  check(prior_px >= 0.0 && prior_px <= 1e3, w, "prior_px", prior_px, "0..1000");
  check(search_half_length >= 0 && search_half_length <= 30, w, "search_half_length",
        search_half_length, "0..30");
  check(levels >= 0 && levels <= 6, w, "levels", levels, "0..6");
  for (double k : start_scales) check(k >= 0.25 && k <= 4.0, w, "start_scales", k, "0.25..4");
  check(cascade_restarts >= 0 && cascade_restarts <= 10, w, "cascade_restarts", cascade_restarts,
        "0..10");
  check(start_scales_above >= 0.0 && start_scales_above <= 1e6, w, "start_scales_above",
        start_scales_above, "0..1e6");
  for (double k : rescue_scales) check(k >= 0.25 && k <= 4.0, w, "rescue_scales", k, "0.25..4");
  check(rescue_above >= 0.0 && rescue_above <= 1e6, w, "rescue_above", rescue_above, "0..1e6");
  check(rescue_gain >= 0.0 && rescue_gain < 1.0, w, "rescue_gain", rescue_gain, "[0, 1)");
}

Shape initial_shape(const AsmModel& model, const FaceBox& box, BoxSource source) {
  // A fallback cascade's box has its own convention, learned like the first one's.
  const bool second = source == BoxSource::kDetector && box.from_fallback;
  const BoxMapping& m =
      second && model.fallback_box.valid() ? model.fallback_box : model.mapping(source);
  if (!m.valid()) {
    throw InvalidArgument(std::string("initial_shape: the model has no ") +
                          (source == BoxSource::kDetector ? "detector" : "points") +
                          " box mapping (no training face was matched)");
  }
  return place_in_box(m, box);
}

namespace {

struct CascadeFit {
  Shape shape;
  Shape before_local;  // the last run's estimate before its local stages (empty: none)
};

// The cascade from `start`, then `restarts` times from the mean shape at the last result's pose;
// `source` is the runs' reduced photo. The local stages refine only the last run: the others'
// results only place the next start (on the validation split the same figures as local stages
// in every run, for a third of their cost).
CascadeFit cascade_with_restarts(const AsmModel& model, const cv::Mat& gray, const Shape& start,
                                 int restarts, FrameSource& source) {
  const Shape mean = model.shape_model.mean_shape();
  Shape estimate = start;
  for (int k = 0; k < restarts; ++k) {
    estimate = run_cascade(model, gray, estimate, source, false);
    estimate = align_similarity(mean, estimate).apply(mean);
  }
  CascadeFit r;
  r.shape = run_cascade(model, gray, estimate, source, false);
  if (model.cascade.options.local_stages > 0) {
    r.before_local = r.shape;
    r.shape = run_local_stages(model, gray, r.shape, source);
  }
  return r;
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
  if (!options.start_scales.empty()) {
    FitOptions one = options;
    one.start_scales.clear();
    FitResult best = fit(model, gray, start, one);
    double best_cost = profile_cost(model, gray, best);
    best.profile_cost = best_cost;
    if (options.start_scales_above > 0 && best_cost <= options.start_scales_above) return best;
    for (double k : options.start_scales) {
      FitResult other = fit(model, gray, scaled_about_centroid(start, k), one);
      const double cost = profile_cost(model, gray, other);
      if (cost < best_cost) {
        best = std::move(other);
        best_cost = cost;
        best.profile_cost = cost;
      }
    }
    return best;
  }
  SearchMethod search = options.search;
  if (search == SearchMethod::kAuto)
    search = model.cascade.empty() ? SearchMethod::kProfile : SearchMethod::kCascade;
  if (search != SearchMethod::kProfile && model.cascade.empty())
    throw InvalidArgument(std::string("fit: --search ") + to_string(search) +
                          " needs a model with a cascade (mien-asm-train --cascade-stages)");
  if (search != SearchMethod::kProfile) {
    const int restarts = options.cascade_restarts;
    FrameSource source;
    CascadeFit refined = cascade_with_restarts(model, gray, start, restarts, source);
    if (options.mirror_average) {
      cv::Mat flipped;
      cv::flip(gray, flipped, 1);
      FrameSource flipped_source;
      const CascadeFit other = cascade_with_restarts(
          model, flipped, mirror_shape(start, model.scheme, gray.cols), restarts, flipped_source);
      auto average = [&](const Shape& a, const Shape& mirrored) {
        const Shape b = mirror_shape(mirrored, model.scheme, gray.cols);
        return Shape::from_vector(0.5 * (a.as_vector() + b.as_vector()));
      };
      refined.shape = average(refined.shape, other.shape);
      if (refined.before_local.size() > 0)
        refined.before_local = average(refined.before_local, other.before_local);
    }
    if (search == SearchMethod::kBoth) {
      FitOptions profile = options;
      profile.search = SearchMethod::kProfile;
      return fit(model, gray, refined.shape, profile);
    }
    FitResult r;
    r.shape = refined.shape;
    r.before_local = refined.before_local;
    r.status = FitStatus::kConverged;
    r.source = std::move(source);
    return r;
  }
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
    // The paper's fitting step 2 reads the level's features, prepared once per level.
    const Descriptor& descriptor_kind = descriptor(pm.options.kind);
    const int k = pm.options.half_length;
    const FeatureImage features = descriptor_kind.prepare(pyr[level], k);
    int it = 0;
    converged = false;
    while (it < options.max_iterations) {
      ++it;
      const Shape y = descriptor_kind.search(features, pm.models[level], x, model.scheme, k, m);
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
