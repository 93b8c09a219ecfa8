#include "mien/shape/landmarker.hpp"

#include <chrono>
#include <cmath>

#include "mien/shape/similarity.hpp"

namespace mien::shape {
namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// The start box, or a failure, by the options' rule.
bool find_box(FaceDetector& detector, const cv::Mat& gray, const LocateOptions& options,
              const std::optional<Shape>& truth, LocateResult& r) {
  if (options.start == StartBox::kTruthBox) {
    if (!truth) {
      r.failure = "no landmarks to make the start box from";
      return false;
    }
    r.box = {points_box(*truth), 0.0};
    return true;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<FaceBox> faces = detector.detect(gray);
  r.detect_ms = ms_since(t0);
  r.n_faces = int(faces.size());
  if (faces.empty()) {
    r.failure = "no face found";
    return false;
  }
  r.box = faces.front();  // largest first
  if (options.start == StartBox::kMatchingDetection && truth) {
    const int k = match_detection(faces, *truth);
    if (k >= 0) {
      r.box = faces[k];
      return true;
    }
    // None matches: with second opinions on, the detector's later passes may find the face.
    if (options.second_opinion_above > 0) {
      const auto t1 = std::chrono::steady_clock::now();
      const std::vector<FaceBox> later = detector.detect(gray, true);
      r.detect_ms += ms_since(t1);
      r.second_opinion = true;
      const int m = match_detection(later, *truth);
      if (m >= 0) {
        r.box = later[m];
        return true;
      }
    }
    r.failure = "no detected face matches its .pts";
    return false;
  }
  return true;
}

// The fit's profile cost, computed unless the fit did.
double cost_of(const AsmModel& model, const cv::Mat& gray, const FitResult& fit) {
  return std::isfinite(fit.profile_cost) ? fit.profile_cost
                                         : profile_cost(model, gray, fit.shape, fit.source);
}

// FitOptions::rescue_above: a fit that looks unlike a face is fitted again from larger starts;
// one is kept only where it costs clearly less and its centre lies inside the start box grown to
// twice its size (a box on part of a face lies around that face's centre; in a photo of several
// faces a larger start must not move to another).
void rescue(const AsmModel& model, const cv::Mat& gray, const Shape& start,
            const FitOptions& options, LocateResult& r) {
  if (options.rescue_above <= 0 || options.rescue_scales.empty() || model.profiles.models.empty())
    return;
  const double cost = cost_of(model, gray, *r.fit);
  r.fit->profile_cost = cost;
  if (cost <= options.rescue_above) return;
  FitOptions one = options;
  one.start_scales.clear();
  double wanted = cost * (1.0 - options.rescue_gain);
  for (double k : options.rescue_scales) {
    FitResult other = fit(model, gray, scaled_about_centroid(start, k), one);
    const Eigen::RowVector2d c = other.shape.centroid();
    const cv::Rect2d& b = r.box.box;
    if (!cv::Rect2d(b.x - b.width / 2, b.y - b.height / 2, 2 * b.width, 2 * b.height)
             .contains(cv::Point2d(c.x(), c.y())))
      continue;
    other.profile_cost = profile_cost(model, gray, other.shape, other.source);
    if (other.profile_cost < wanted) {
      wanted = other.profile_cost;
      r.fit = std::move(other);
      r.rescue_scale = k;
    }
  }
}

// `rescuable`: the box may hold part of the face (a detector's or a user's; an annotation's box
// does not, and the protocol's fit from it measures the search alone).
void fit_from_box(const AsmModel& model, const cv::Mat& gray, BoxSource source,
                  const FitOptions& options, LocateResult& r, bool rescuable = true) {
  const auto t0 = std::chrono::steady_clock::now();
  r.fit = fit(model, gray, initial_shape(model, r.box, source), options);
  // A face found only in the turned image may be an upright face the upright search missed: its
  // start is then turned the wrong way. The start upright in the same box is fitted too, and the
  // fit whose points look more like the training faces' is kept (profile_cost).
  if (r.box.roll_deg != 0.0) {
    const FitResult upright =
        fit(model, gray, initial_shape(model, FaceBox(r.box.box, 0.0), source), options);
    const double turned_cost = profile_cost(model, gray, r.fit->shape, r.fit->source);
    const double upright_cost = profile_cost(model, gray, upright.shape, upright.source);
    r.fit->profile_cost = turned_cost;
    if (upright_cost < turned_cost) {
      r.fit = upright;
      r.fit->profile_cost = upright_cost;
      r.box.roll_deg = 0.0;
    }
  }
  if (rescuable) rescue(model, gray, initial_shape(model, r.box, source), options, r);
  r.fit_ms = ms_since(t0);
}

// LocateOptions::second_opinion_above: a fit that looks unlike a face is compared with the fit
// of the detector's later passes' box (matching the truth where the protocol asks), and the one
// that costs less is kept.
void second_opinion(const AsmModel& model, FaceDetector& detector, const cv::Mat& gray,
                    const LocateOptions& options, const std::optional<Shape>& truth,
                    LocateResult& r) {
  const double cost = cost_of(model, gray, *r.fit);
  r.fit->profile_cost = cost;
  // A box from the later passes already (the first cascade found nothing, or matched nothing).
  if (r.second_opinion || r.box.from_fallback || r.box.roll_deg != 0.0) return;
  if (cost <= options.second_opinion_above) return;
  r.second_opinion = true;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<FaceBox> faces = detector.detect(gray, true);
  r.detect_ms += ms_since(t0);
  if (faces.empty()) return;
  int k = 0;
  if (options.start == StartBox::kMatchingDetection && truth) k = match_detection(faces, *truth);
  if (k < 0) return;
  LocateResult other;
  other.box = faces[k];
  fit_from_box(model, gray, BoxSource::kDetector, options.fit, other);
  r.fit_ms += other.fit_ms;
  other.fit->profile_cost = cost_of(model, gray, *other.fit);
  if (other.fit->profile_cost < cost) {
    r.fit = other.fit;
    r.box = other.box;
    r.rescue_scale = other.rescue_scale;
  }
}

}  // namespace

LocateResult locate_landmarks(const AsmModel& model, FaceDetector& detector, const cv::Mat& gray,
                              const LocateOptions& options, const std::optional<Shape>& truth) {
  LocateResult r;
  if (!find_box(detector, gray, options, truth, r)) return r;
  const BoxSource source =
      options.start == StartBox::kTruthBox ? BoxSource::kPoints : BoxSource::kDetector;
  fit_from_box(model, gray, source, options.fit, r, options.start != StartBox::kTruthBox);
  if (source == BoxSource::kDetector && options.second_opinion_above > 0)
    second_opinion(model, detector, gray, options, truth, r);
  return r;
}

std::vector<LocateResult> locate_every_face(const AsmModel& model, FaceDetector& detector,
                                            const cv::Mat& gray, const FitOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<FaceBox> faces = detector.detect_all_sizes(gray);
  const double detect_ms = ms_since(t0);
  std::vector<LocateResult> out(faces.size());
  for (size_t k = 0; k < faces.size(); ++k) {
    LocateResult& r = out[k];
    r.box = faces[k];
    r.n_faces = int(faces.size());
    r.detect_ms = detect_ms / double(faces.size());  // the one search, shared out
    fit_from_box(model, gray, BoxSource::kDetector, options, r);
  }
  return out;
}

LocateResult locate_in_box(const AsmModel& model, const cv::Mat& gray, const FaceBox& box,
                           BoxSource source, const FitOptions& options) {
  LocateResult r;
  r.box = box;
  fit_from_box(model, gray, source, options, r);
  return r;
}

}  // namespace mien::shape
