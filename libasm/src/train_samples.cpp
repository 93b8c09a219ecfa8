// Training, first half: from image files to samples in memory (section 2.1 of the paper: the
// landmarks, and the descriptors around them at every pyramid level).
#include <algorithm>
#include <cmath>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/shape/train.hpp"
#include "mien/shape/working_frame.hpp"

namespace mien::shape {
namespace {

std::vector<Eigen::MatrixXd> sample_descriptors(const cv::Mat& gray, const Shape& shape,
                                                const Scheme& scheme, const ProfileOptions& po) {
  const WorkingFrame frame =
      make_working_frame(gray, shape, po.face_rms_px, po.upright ? eye_roll(shape, scheme) : 0.0);
  const std::vector<cv::Mat> pyr = build_pyramid(frame.image, po.levels);
  const Shape working = frame.to_working(shape);
  const Descriptor& d = descriptor(po.kind);
  std::vector<Eigen::MatrixXd> out(po.levels);
  for (int l = 0; l < po.levels; ++l) {
    const Shape at_level(Points(working.points() / double(1 << l)));
    d.sample(d.prepare(pyr[l], po.half_length), at_level, scheme, po.half_length, out[l]);
  }
  return out;
}

// One image's sample, or the reason it cannot be used.
struct Collected {
  TrainingSample sample;
  std::vector<std::vector<Eigen::MatrixXd>> descriptors;  // [copy][level]: points x length
  std::string skip_reason;                                // empty: used
  bool detector_missed = false;
};

// The image and its landmarks, or the reason they are unusable.
bool read_sample(const ListEntry& e, const Scheme& scheme, Collected& c, cv::Mat& gray) {
  try {
    const auto shape = load_landmarks(e, scheme.n_points);
    if (!shape) {
      c.skip_reason = "no landmarks (.pts) for this image";
      return false;
    }
    c.sample.shape = *shape;
    gray = read_image(e.image, cv::IMREAD_GRAYSCALE);
  } catch (const std::exception& ex) {
    c.skip_reason = ex.what();
    return false;
  }
  const cv::Rect2d bb = c.sample.shape.bounding_box();
  if (bb.x + bb.width < 0 || bb.y + bb.height < 0 || bb.x > gray.cols || bb.y > gray.rows ||
      c.sample.shape.rms_radius() < 5.0) {
    c.skip_reason = "landmarks lie outside the image or span under 5 px";
    return false;
  }
  return true;
}

// The descriptors of the image and, with mirroring, of its flip.
bool sample_copies(const cv::Mat& gray, const Scheme& scheme, const TrainOptions& options,
                   Collected& c) {
  TrainingSample& s = c.sample;
  try {
    c.descriptors.push_back(sample_descriptors(gray, s.shape, scheme, options.profile));
    s.shapes_for_model.push_back(s.shape);
    if (options.mirror) {
      cv::Mat flipped;
      cv::flip(gray, flipped, 1);
      const Shape m = mirror_shape(s.shape, scheme, gray.cols);
      c.descriptors.push_back(sample_descriptors(flipped, m, scheme, options.profile));
      s.shapes_for_model.push_back(m);
    }
  } catch (const std::exception& ex) {
    c.skip_reason = std::string("profile sampling failed: ") + ex.what();
    return false;
  }
  return true;
}

// The first cascade alone (`primary`) or the fallback cascade alone: each learns its own box
// mapping, from every image where it finds the face.
DetectorConfig one_cascade(const DetectorConfig& d, bool primary) {
  DetectorConfig c = d;
  if (!primary) c.cascade = d.fallback_cascade;
  c.fallback_cascade.clear();
  return c;
}

Collected collect_one(const ListEntry& e, const Scheme& scheme, const TrainOptions& options,
                      std::unique_ptr<FaceDetector>& detector,
                      std::unique_ptr<FaceDetector>& fallback) {
  Collected c;
  c.sample.image = e.image;
  cv::Mat gray;
  if (!read_sample(e, scheme, c, gray) || !sample_copies(gray, scheme, options, c)) {
    c.sample = TrainingSample{e.image, Shape(), {}, std::nullopt, std::nullopt};
    c.descriptors.clear();
    return c;
  }
  if (!options.learn_detector_box) return c;
  if (!detector) detector = std::make_unique<FaceDetector>(one_cascade(options.detector, true));
  const std::vector<FaceBox> faces = detector->detect(gray);
  const int match = match_detection(faces, c.sample.shape);
  if (match >= 0) {
    c.sample.in_detector_box = normalise_to_box(c.sample.shape, faces[match]);
  } else {
    c.detector_missed = true;
  }
  if (options.detector.fallback_cascade.empty()) return c;
  if (!fallback) fallback = std::make_unique<FaceDetector>(one_cascade(options.detector, false));
  const std::vector<FaceBox> second = fallback->detect(gray);
  const int found = match_detection(second, c.sample.shape);
  if (found >= 0) c.sample.in_fallback_box = normalise_to_box(c.sample.shape, second[found]);
  return c;
}

}  // namespace

Shape mirror_shape(const Shape& s, const Scheme& scheme, int image_width) {
  if (s.size() != scheme.n_points)
    throw InvalidArgument("mirror_shape: size differs from the scheme");
  Shape out(s.size());
  for (int i = 0; i < s.size(); ++i) {
    const int j = scheme.mirror[i];
    out.set(j, image_width - 1 - s.x(i), s.y(i));
  }
  return out;
}

TrainingSamples collect_samples(const std::vector<ListEntry>& entries, const Scheme& scheme,
                                const TrainOptions& options, const ProgressFn& progress) {
  options.validate();
  const int n = static_cast<int>(entries.size());
  std::vector<Collected> collected(n);
  const int threads = resolve_threads(options.threads);
  // One cascade per worker: cv::CascadeClassifier is not safe to share between threads.
  std::vector<std::unique_ptr<FaceDetector>> detectors(threads), fallbacks(threads);
  // Each worker sums its images' descriptors; exact sums make the total independent of which
  // worker took which image.
  const ProfileStatistics none(options.profile, scheme.n_points);
  std::vector<ProfileStatistics> sums(threads, none);
  parallel_for_progress(n, threads, "train: images", progress, [&](int i, int slot) {
    Collected& c = collected[i];
    c = collect_one(entries[i], scheme, options, detectors[slot], fallbacks[slot]);
    if (!c.skip_reason.empty()) return;
    ProfileStatistics mine = none;
    try {
      for (const auto& copy : c.descriptors) mine.add(copy);
      sums[slot] += mine;
    } catch (const InvalidArgument& ex) {
      c.skip_reason = std::string("profile sampling failed: ") + ex.what();
    }
    c.descriptors.clear();
  });
  TrainingSamples out;
  out.n_listed = n;
  out.profiles = none;
  for (const ProfileStatistics& s : sums) out.profiles += s;
  for (int i = 0; i < n; ++i) {
    Collected& c = collected[i];
    if (!c.skip_reason.empty()) {
      out.skipped.push_back({c.sample.image, c.skip_reason});
      out.skipped_at.push_back(i);
      continue;
    }
    if (c.detector_missed) out.detector_missed.push_back(c.sample.image);
    out.used.push_back(std::move(c.sample));
    out.used_at.push_back(i);
  }
  return out;
}

AffineCopy affine_copy(const cv::Mat& gray, const Shape& truth, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, jitter);
  const double sx = std::exp(g(rng)), sy = std::exp(g(rng)), shear = g(rng);
  const Eigen::RowVector2d c = truth.centroid();
  Points p = truth.points();
  for (int i = 0; i < p.rows(); ++i) {
    const double dx = p(i, 0) - c.x(), dy = p(i, 1) - c.y();
    p(i, 0) = sx * dx + shear * dy;
    p(i, 1) = sy * dy;
  }
  const double half = 1.25 * std::max(p.col(0).maxCoeff() - p.col(0).minCoeff(),
                                      p.col(1).maxCoeff() - p.col(1).minCoeff());
  p.array() += half;  // the copy's origin at the cut's corner
  const cv::Matx23d warp(sx, shear, half - sx * c.x() - shear * c.y(), 0, sy, half - sy * c.y());
  AffineCopy out;
  const int side = int(std::ceil(2 * half));
  cv::warpAffine(gray, out.gray, warp, cv::Size(side, side), cv::INTER_LINEAR,
                 cv::BORDER_REPLICATE);
  out.truth = Shape(std::move(p));
  return out;
}

}  // namespace mien::shape
