#include "mien/shape/train.hpp"

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "mien/core/digest.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/shape/procrustes.hpp"
#include "mien/shape/working_frame.hpp"

namespace mien::shape {
namespace {

// Everything one training image contributes.
struct SampleData {
  bool used = false;
  std::string skip_reason;
  Shape shape;  // image coordinates
  bool detected = false;
  Shape in_detector_box;
  // [copy (original, mirrored)][level] -> (points x profile length)
  std::vector<std::vector<Eigen::MatrixXd>> profiles;
  std::vector<Shape> shapes_for_model;  // the original and, if mirrored, the flipped shape
};

std::vector<Eigen::MatrixXd> sample_training_profiles(const cv::Mat& gray, const Shape& shape,
                                                      const Scheme& scheme,
                                                      const ProfileOptions& po) {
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

BoxMapping mean_mapping(const std::vector<Shape>& in_box) {
  BoxMapping m;
  m.n_samples = static_cast<int>(in_box.size());
  if (in_box.empty()) return m;
  Points sum = Points::Zero(in_box.front().size(), 2);
  for (const Shape& s : in_box) sum += s.points();
  m.mean_in_box = Shape(Points(sum / double(in_box.size())));
  double sq = 0.0;
  for (const Shape& s : in_box) sq += (s.points() - m.mean_in_box.points()).squaredNorm();
  m.rms_error = std::sqrt(sq / (double(in_box.size()) * m.mean_in_box.size()));
  return m;
}

}  // namespace

void TrainOptions::validate() const {
  shape.validate();
  profile.validate();
  detector.validate();
}

std::string TrainOptions::describe() const {
  std::ostringstream o;
  o << "profile=" << to_string(profile.kind) << " variance_kept=" << shape.variance_kept
    << " max_modes=" << shape.max_modes << " tangent_projection=" << shape.tangent_projection
    << " levels=" << profile.levels << " half_length=" << profile.half_length
    << " search_half_length=" << profile.search_half_length
    << " face_rms_px=" << profile.face_rms_px << " regularisation=" << profile.regularisation
    << " upright=" << profile.upright << " mirror=" << mirror << " cascade=" << detector.cascade;
  return o.str();
}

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

TrainResult train(const std::vector<ListEntry>& entries, const Scheme& scheme,
                  const TrainOptions& options, const ProgressFn& progress) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(entries.size());
  std::vector<SampleData> data(n);
  const int threads = resolve_threads(options.threads);
  // One cascade per worker: cv::CascadeClassifier is not safe to share between threads.
  std::vector<std::unique_ptr<FaceDetector>> detectors(threads);
  parallel_for_progress(n, threads, "train: images", progress, [&](int i, int slot) {
    if (options.learn_detector_box && !detectors[slot])
      detectors[slot] = std::make_unique<FaceDetector>(options.detector);
    SampleData& d = data[i];
    const ListEntry& e = entries[i];
    try {
      const auto shape = load_landmarks(e, scheme.n_points);
      if (!shape) {
        d.skip_reason = "no landmarks (.pts) for this image";
        return;
      }
      d.shape = *shape;
    } catch (const std::exception& ex) {
      d.skip_reason = ex.what();
      return;
    }
    cv::Mat gray;
    try {
      gray = read_image(e.image, cv::IMREAD_GRAYSCALE);
    } catch (const std::exception& ex) {
      d.skip_reason = ex.what();
      return;
    }
    const cv::Rect2d bb = d.shape.bounding_box();
    if (bb.x + bb.width < 0 || bb.y + bb.height < 0 || bb.x > gray.cols || bb.y > gray.rows ||
        d.shape.rms_radius() < 5.0) {
      d.skip_reason = "landmarks lie outside the image or span under 5 px";
      return;
    }
    try {
      d.profiles.push_back(sample_training_profiles(gray, d.shape, scheme, options.profile));
      d.shapes_for_model.push_back(d.shape);
      if (options.mirror) {
        cv::Mat flipped;
        cv::flip(gray, flipped, 1);
        const Shape m = mirror_shape(d.shape, scheme, gray.cols);
        d.profiles.push_back(sample_training_profiles(flipped, m, scheme, options.profile));
        d.shapes_for_model.push_back(m);
      }
    } catch (const std::exception& ex) {
      d.skip_reason = std::string("profile sampling failed: ") + ex.what();
      d.profiles.clear();
      d.shapes_for_model.clear();
      return;
    }
    d.used = true;
    if (!options.learn_detector_box) return;
    const std::vector<cv::Rect2d> faces = detectors[slot]->detect(gray);
    const int match = match_detection(faces, d.shape);
    if (match >= 0) {
      d.detected = true;
      d.in_detector_box = normalise_to_box(d.shape, faces[match]);
    }
  });

  TrainResult result;
  TrainReport& rep = result.report;
  rep.n_listed = n;
  std::vector<Shape> shapes, detector_in_box, points_in_box;
  std::ostringstream digest;
  digest.imbue(std::locale::classic());
  digest << std::setprecision(6);
  for (int i = 0; i < n; ++i) {
    SampleData& d = data[i];
    if (!d.used) {
      rep.skipped.push_back({entries[i].image, d.skip_reason});
      continue;
    }
    ++rep.n_used;
    digest << file_stem(entries[i].image) << ':';
    for (int p = 0; p < d.shape.size(); ++p) digest << d.shape.x(p) << ',' << d.shape.y(p) << ';';
    for (const Shape& s : d.shapes_for_model) {
      shapes.push_back(s);
      points_in_box.push_back(normalise_to_box(s, points_box(s)));
    }
    if (d.detected) {
      detector_in_box.push_back(d.in_detector_box);
    } else if (options.learn_detector_box) {
      rep.detector_missed.push_back(entries[i].image);
    }
  }
  if (shapes.size() < 2) {
    throw InvalidArgument("train: fewer than 2 usable training images (" +
                          std::to_string(rep.n_used) + " of " + std::to_string(n) + ")");
  }
  if (progress) progress("train: shape model", 0, 1);
  const ProcrustesResult gpa = generalised_procrustes(shapes);
  rep.procrustes_iterations = gpa.iterations;
  rep.procrustes_converged = gpa.converged;
  AsmModel& model = result.model;
  model.scheme = scheme;
  model.shape_model = build_shape_model(gpa.aligned, gpa.mean, options.shape);
  if (progress) progress("train: shape model", 1, 1);

  const int levels = options.profile.levels;
  const int len = options.profile.descriptor_length();
  std::vector<std::vector<Eigen::MatrixXd>> samples(
      levels, std::vector<Eigen::MatrixXd>(scheme.n_points, Eigen::MatrixXd(shapes.size(), len)));
  int row = 0;
  for (const SampleData& d : data) {
    for (const auto& copy : d.profiles) {
      for (int l = 0; l < levels; ++l) {
        for (int p = 0; p < scheme.n_points; ++p) samples[l][p].row(row) = copy[l].row(p);
      }
      ++row;
    }
  }
  model.profiles = build_profile_model(samples, options.profile);
  model.detector = options.detector;
  model.points_box = mean_mapping(points_in_box);
  model.detector_box = mean_mapping(detector_in_box);
  if (!model.detector_box.valid()) {
    model.detector_box.mean_in_box = Shape(scheme.n_points);
  }
  model.info.provenance = provenance_now(options.producer, fnv1a_hex(digest.str()));
  model.info.options = options.describe();
  model.info.n_images = n;
  model.info.n_used = rep.n_used;
  model.info.mirrored = options.mirror;
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace mien::shape
