#include "mien/shape/landmarker.hpp"

#include <chrono>
#include <cmath>
#include <optional>

#include "mien/shape/similarity.hpp"

namespace mien::shape {
namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// The start box, or a failure, by the options' rule.
// `others`: with the largest detection, the detector's other boxes (largest first).
bool find_box(FaceDetector& detector, const cv::Mat& gray, const LocateOptions& options,
              const std::optional<Shape>& truth, LocateResult& r, std::vector<FaceBox>& others) {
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
  if (options.start == StartBox::kLargestDetection) others.assign(faces.begin() + 1, faces.end());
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
  return std::isfinite(fit.profile_cost) ? fit.profile_cost : profile_cost(model, gray, fit);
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
    other.profile_cost = profile_cost(model, gray, other);
    if (other.profile_cost < wanted) {
      wanted = other.profile_cost;
      r.fit = std::move(other);
      r.rescue_scale = k;
    }
  }
}

// The fit from `r.box` (the rescue comes after, once a box is chosen: rescue_kept).
void fit_from_box(const AsmModel& model, const cv::Mat& gray, BoxSource source,
                  const FitOptions& options, LocateResult& r) {
  const auto t0 = std::chrono::steady_clock::now();
  r.fit = fit(model, gray, initial_shape(model, r.box, source), options);
  // A face found only in the turned image may be an upright face the upright search missed: its
  // start is then turned the wrong way. The start upright in the same box is fitted too, and the
  // fit whose points look more like the training faces' is kept (profile_cost).
  if (r.box.roll_deg != 0.0) {
    const FitResult upright =
        fit(model, gray, initial_shape(model, FaceBox(r.box.box, 0.0), source), options);
    const double turned_cost = profile_cost(model, gray, *r.fit);
    const double upright_cost = profile_cost(model, gray, upright);
    r.fit->profile_cost = turned_cost;
    if (upright_cost < turned_cost) {
      r.fit = upright;
      r.fit->profile_cost = upright_cost;
      r.box.roll_deg = 0.0;
    }
  }
  r.fit_ms = ms_since(t0);
}

// The rescue of the fit kept from `r.box`, once a face's box is chosen (a detector's or a
// user's box may hold part of the face; an annotation's does not, and the protocol's fit from it
// measures the search alone). Once, not for every box tried: the second opinions and the false
// boxes are judged by the fits from their own starts, as the start sizes are.
void rescue_kept(const AsmModel& model, const cv::Mat& gray, BoxSource source,
                 const FitOptions& options, LocateResult& r) {
  const auto t0 = std::chrono::steady_clock::now();
  rescue(model, gray, initial_shape(model, r.box, source), options, r);
  r.fit_ms += ms_since(t0);
}

bool rejects_false_boxes(const AsmModel& model, const LocateOptions& options) {
  return options.reject_above > 0 && !model.profiles.models.empty();
}

// LocateOptions::reject_above: the fit of a detector's box by `options`, unless the fit from the
// box's own start looks like no face (its profile cost above reject_above; the judgement is made
// before any other start size is tried, since those can fit a face-like shape to clutter).
// Returns false for no face, `r.fit` then the one-start fit.
bool fit_if_a_face(const AsmModel& model, const cv::Mat& gray, const LocateOptions& options,
                   LocateResult& r) {
  FitOptions one = options.fit;
  one.start_scales.clear();
  fit_from_box(model, gray, BoxSource::kDetector, one, r);
  r.fit->profile_cost = cost_of(model, gray, *r.fit);
  if (r.fit->profile_cost > options.reject_above) return false;
  if (!options.fit.start_scales.empty()) {
    const double ms = r.fit_ms;
    fit_from_box(model, gray, BoxSource::kDetector, options.fit, r);
    r.fit_ms += ms;
  }
  return true;
}

// From the largest detection (`r.box`; `others`: the detector's other boxes, largest first): the
// first box whose fit looks like a face is kept; where none does, the box whose fit costs least.
void fit_the_largest_face(const AsmModel& model, const cv::Mat& gray, const LocateOptions& options,
                          const std::vector<FaceBox>& others, LocateResult& r) {
  std::vector<FaceBox> boxes{r.box};
  boxes.insert(boxes.end(), others.begin(), others.end());
  double spent_ms = 0.0;
  std::optional<LocateResult> cheapest;
  for (size_t k = 0; k < boxes.size(); ++k) {
    LocateResult c;
    c.box = boxes[k];
    const bool face = fit_if_a_face(model, gray, options, c);
    spent_ms += c.fit_ms;
    if (face || !cheapest || c.fit->profile_cost < cheapest->fit->profile_cost) {
      c.rejected = int(k);
      cheapest = std::move(c);
    }
    if (face) break;
  }
  const bool face = cheapest->fit->profile_cost <= options.reject_above;
  if (!face && !options.fit.start_scales.empty()) {  // the cheapest, fitted by the options
    const double ms = spent_ms;
    fit_from_box(model, gray, BoxSource::kDetector, options.fit, *cheapest);
    spent_ms = ms + cheapest->fit_ms;
  }
  r.fit = cheapest->fit;
  r.box = cheapest->box;
  r.rescue_scale = cheapest->rescue_scale;
  r.rejected = cheapest->rejected;
  r.fit_ms = spent_ms;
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
  std::vector<FaceBox> others;
  if (!find_box(detector, gray, options, truth, r, others)) return r;
  const BoxSource source =
      options.start == StartBox::kTruthBox ? BoxSource::kPoints : BoxSource::kDetector;
  if (!others.empty() && rejects_false_boxes(model, options)) {
    fit_the_largest_face(model, gray, options, others, r);
  } else {
    fit_from_box(model, gray, source, options.fit, r);
  }
  if (source == BoxSource::kDetector && options.second_opinion_above > 0)
    second_opinion(model, detector, gray, options, truth, r);
  if (source == BoxSource::kDetector) rescue_kept(model, gray, source, options.fit, r);
  return r;
}

std::vector<LocateResult> locate_every_face(const AsmModel& model, FaceDetector& detector,
                                            const cv::Mat& gray, const LocateOptions& options,
                                            int* rejected) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<FaceBox> faces = detector.detect_all_sizes(gray);
  const double detect_ms = ms_since(t0);
  std::vector<LocateResult> out;
  int dropped = 0;
  for (const FaceBox& face : faces) {
    LocateResult r;
    r.box = face;
    r.n_faces = int(faces.size());
    if (!rejects_false_boxes(model, options)) {
      fit_from_box(model, gray, BoxSource::kDetector, options.fit, r);
    } else if (!fit_if_a_face(model, gray, options, r)) {
      ++dropped;
      continue;
    }
    rescue_kept(model, gray, BoxSource::kDetector, options.fit, r);
    out.push_back(std::move(r));
  }
  for (LocateResult& r : out) r.detect_ms = detect_ms / double(out.size());  // the one search
  if (rejected) *rejected = dropped;
  return out;
}

LocateResult locate_in_box(const AsmModel& model, const cv::Mat& gray, const FaceBox& box,
                           BoxSource source, const FitOptions& options) {
  LocateResult r;
  r.box = box;
  fit_from_box(model, gray, source, options, r);
  rescue_kept(model, gray, source, options, r);
  return r;
}

}  // namespace mien::shape
