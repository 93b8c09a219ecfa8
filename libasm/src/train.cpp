#include "mien/shape/train.hpp"

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <opencv2/core.hpp>
#include <sstream>

#include "mien/core/digest.hpp"
#include "mien/core/error.hpp"
#include "mien/shape/cascade.hpp"
#include "mien/shape/procrustes.hpp"

namespace mien::shape {
namespace {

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
  cascade.validate();
}

std::string TrainOptions::describe() const {
  std::ostringstream o;
  o << "profile=" << to_string(profile.kind) << " variance_kept=" << shape.variance_kept
    << " max_modes=" << shape.max_modes << " tangent_projection=" << shape.tangent_projection
    << " levels=" << profile.levels << " half_length=" << profile.half_length
    << " search_half_length=" << profile.search_half_length
    << " face_rms_px=" << profile.face_rms_px << " regularisation=" << profile.regularisation
    << " upright=" << profile.upright << " mirror=" << mirror << " cascade=" << detector.cascade;
  if (!detector.fallback_cascade.empty()) o << " fallback_cascade=" << detector.fallback_cascade;
  // Only with a cascade: the options of models without one read as before.
  if (cascade.stages > 0) {
    o << " cascade_stages=" << cascade.stages << " cascade_cells=";
    for (int s = 0; s < cascade.stages; ++s) o << (s ? "," : "") << cascade.cell(s);
    o << " cascade_face_rms_px=" << cascade.face_rms_px << " cascade_starts=" << cascade.starts
      << " cascade_regularisation=" << cascade.regularisation;
    if (cascade.local_stages > 0) {
      o << " cascade_local_stages=" << cascade.local_stages
        << " cascade_local_reach=" << cascade.local_reach;
    }
  }
  return o.str();
}

namespace {

// The digest of the training set (names and landmarks) that the model records.
std::string samples_digest(const TrainingSamples& samples) {
  std::ostringstream digest;
  digest.imbue(std::locale::classic());
  digest << std::setprecision(6);
  for (const TrainingSample& d : samples.used) {
    digest << file_stem(d.image) << ':';
    for (int p = 0; p < d.shape.size(); ++p) digest << d.shape.x(p) << ',' << d.shape.y(p) << ';';
  }
  return fnv1a_hex(digest.str());
}

}  // namespace

TrainResult train_from_samples(const TrainingSamples& samples, const Scheme& scheme,
                               const TrainOptions& options, const ProgressFn& progress) {
  options.validate();
  TrainResult result;
  TrainReport& rep = result.report;
  rep.n_listed = samples.n_listed;
  rep.n_used = int(samples.used.size());
  rep.skipped = samples.skipped;
  rep.detector_missed = samples.detector_missed;
  std::vector<Shape> shapes, detector_in_box, points_in_box, fallback_in_box;
  for (const TrainingSample& d : samples.used) {
    for (const Shape& s : d.shapes_for_model) {
      shapes.push_back(s);
      points_in_box.push_back(normalise_to_box(s, points_box(s)));
    }
    if (d.in_detector_box) detector_in_box.push_back(*d.in_detector_box);
    if (d.in_fallback_box) fallback_in_box.push_back(*d.in_fallback_box);
  }
  if (shapes.size() < 2) {
    throw InvalidArgument("train: fewer than 2 usable training images (" +
                          std::to_string(rep.n_used) + " of " + std::to_string(rep.n_listed) + ")");
  }
  if (samples.profiles.count != (long long)shapes.size())
    throw InvalidArgument("train: the profile statistics hold " +
                          std::to_string(samples.profiles.count) + " descriptors for " +
                          std::to_string(shapes.size()) + " shapes");
  if (progress) progress("train: shape model", 0, 1);
  const ProcrustesResult gpa = generalised_procrustes(shapes);
  rep.procrustes_iterations = gpa.iterations;
  rep.procrustes_converged = gpa.converged;
  AsmModel& model = result.model;
  model.scheme = scheme;
  model.shape_model = build_shape_model(gpa.aligned, gpa.mean, options.shape);
  if (progress) progress("train: shape model", 1, 1);
  model.profiles = build_profile_model(samples.profiles, options.profile);
  model.detector = options.detector;
  model.points_box = mean_mapping(points_in_box);
  model.detector_box = mean_mapping(detector_in_box);
  if (!model.detector_box.valid()) model.detector_box.mean_in_box = Shape(scheme.n_points);
  if (!options.detector.fallback_cascade.empty())
    model.fallback_box = mean_mapping(fallback_in_box);
  model.info.provenance = provenance_now(options.producer, samples_digest(samples));
  model.info.options = options.describe();
  model.info.n_images = rep.n_listed;
  model.info.n_used = rep.n_used;
  model.info.mirrored = options.mirror;
  return result;
}

TrainResult train(const std::vector<ListEntry>& entries, const Scheme& scheme,
                  const TrainOptions& options, const ProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  TrainResult result = train_from_samples(collect_samples(entries, scheme, options, progress),
                                          scheme, options, progress);
  if (options.cascade.stages > 0)
    result.model.cascade = train_cascade(entries, result.model, options.cascade, options.mirror,
                                         options.threads, progress);
  result.report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace mien::shape
