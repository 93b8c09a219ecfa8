// Training the ASM (section 2.1 of the paper, "modelling"): Procrustes, PCA, profile models and
// the detector-box mapping, from images with landmarks.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mien/core/parallel.hpp"
#include "mien/shape/asm_model.hpp"
#include "mien/shape/landmark_io.hpp"
#include "mien/shape/profile_statistics.hpp"

namespace mien::shape {

struct TrainOptions {
  ShapeModelOptions shape;
  ProfileOptions profile;
  DetectorConfig detector;
  CascadeOptions cascade;          // stages 0: no cascade
  bool mirror = false;             // add every image flipped, through the scheme's mirror map
  bool learn_detector_box = true;  // run the detector on every image (most of training's time)
  int threads = 0;                 // 0: all cores
  std::string producer = "libasm";
  void validate() const;
  std::string describe() const;  // "key=value ..." for the model file
};

struct SkippedSample {
  std::string image;
  std::string reason;
};

struct TrainReport {
  int n_listed = 0;
  int n_used = 0;                            // images whose shape and profiles were used
  std::vector<SkippedSample> skipped;        // not used at all, with the reason
  std::vector<std::string> detector_missed;  // used, but the detector did not find the face
  int procrustes_iterations = 0;
  bool procrustes_converged = false;
  double seconds = 0.0;
};

struct TrainResult {
  AsmModel model;
  TrainReport report;
};

// What one training image contributes to the shape model, in memory (its descriptors go into
// TrainingSamples::profiles): its shape and, with mirroring, its flip's.
struct TrainingSample {
  std::string image;
  Shape shape;                           // image coordinates
  std::vector<Shape> shapes_for_model;   // per copy (the image and, with mirroring, its flip)
  std::optional<Shape> in_detector_box;  // the shape in the matching detection's box, if found
  std::optional<Shape> in_fallback_box;  // likewise for the fallback cascade alone
};

struct TrainingSamples {
  int n_listed = 0;
  std::vector<TrainingSample> used;          // in list order
  std::vector<SkippedSample> skipped;        // with the reason
  std::vector<std::string> detector_missed;  // used, but the detector did not find the face
  ProfileStatistics profiles;                // the descriptors of every copy of every used image
  // used[i] is the image used_at[i] of the entries given (skipped likewise): what a part of a
  // list (train_part.hpp) keeps to merge with the others.
  std::vector<int> used_at, skipped_at;
};

// Reads every image and its landmarks and samples the descriptors (and, with
// learn_detector_box, runs the detector) on options.threads workers; the result does not depend
// on their number. Unusable images are skipped with the reason, never fatal.
TrainingSamples collect_samples(const std::vector<ListEntry>& entries, const Scheme& scheme,
                                const TrainOptions& options, const ProgressFn& progress = nullptr);

// Procrustes, PCA, profile models and box mappings from samples in memory. Throws
// InvalidArgument if fewer than 2 samples are given.
TrainResult train_from_samples(const TrainingSamples& samples, const Scheme& scheme,
                               const TrainOptions& options, const ProgressFn& progress = nullptr);

// collect_samples, then train_from_samples. Throws InvalidArgument if fewer than 2 usable images
// remain. Images that cannot be read or whose
// landmarks are missing or malformed are skipped and reported, never fatal.
TrainResult train(const std::vector<ListEntry>& entries, const Scheme& scheme,
                  const TrainOptions& options = {}, const ProgressFn& progress = nullptr);

// Mirrors a shape in an image of the given width (x -> width - 1 - x) and renumbers it through
// the scheme's mirror map.
Shape mirror_shape(const Shape& s, const Scheme& scheme, int image_width);

// A training face seen through a random affine map beyond similarity (CascadeOptions::affine_*):
// stretched by exp(N(0, jitter)) along x and along y and sheared by N(0, jitter) about its
// landmarks' centre, cut to the landmarks' box grown 2.5 times, from a generator seeded by `seed`.
struct AffineCopy {
  cv::Mat gray;
  Shape truth;
};
AffineCopy affine_copy(const cv::Mat& gray, const Shape& truth, double jitter, unsigned seed);

}  // namespace mien::shape
