// How close synthesised expression photos come to real ones: every case (evaluation.hpp) at every
// mu warped from the subject's neutral photo and compared, inside the real face's hull, with the
// real expression photo moved onto the neutral by its rigid points (SSIM, PSNR, fold-overs); and
// the summary per expression and mu. Thread-safety: pure functions; evaluate_warps runs on
// `threads` workers and its result does not depend on their number.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "mien/core/parallel.hpp"
#include "mien/fap/evaluation.hpp"
#include "mien/fap/synthesis.hpp"
#include "mien/fap/texture_apply.hpp"
#include "mien/fap/texture_learn.hpp"

namespace mien::fap {

struct ImageScore {
  double ssim = 0, ssim_baseline = 0, psnr = 0, psnr_baseline = 0;  // baseline: the neutral photo
  // What a viewer sees of the lower face (below the nose tip, inside the jaw), both photos aligned
  // by the eye centres and the nose tip: normalised mean absolute difference (image_similarity.hpp)
  // and SSIM against the real expression photo, of the synthesised and of the neutral photo.
  double lower_mad = 0, lower_mad_baseline = 0, lower_ssim = 0, lower_ssim_baseline = 0;
  // The same for the eyes and brows (the hull of the brows, the eyes, and the eyes moved down by
  // their height, for the skin under the lower lids), the photos aligned on the rigid points (eye
  // corners and nose, which the lids do not move): where sleepiness, a wink and surprise act.
  double eyes_mad = 0, eyes_mad_baseline = 0;
  // Each eye alone ([0]: the scheme's "right_eye", the photo's left; [1]: "left_eye"), its region
  // from its corners (the eye, the lid skin up to below the brow): a wink closes one of them.
  std::array<double, 2> eye_mad{}, eye_mad_baseline{};
  bool ratio_applied = false, interior_applied = false;  // which learned textures acted
  int folded = 0;                                        // triangles the synthesised shape folds
  double step = 1;  // the smallest fraction of a point's move the fold limit kept
  std::vector<std::pair<int, double>> limited;  // the points it held back, with their fraction
  cv::Mat neutral, synthesised, real;           // cut to the face, for contact sheets
};

// Scores one case from its two photos (8-bit BGR) and their landmarks; `texture` (may be null) is
// the expression's learned texture.
ImageScore score_case_images(const shape::Scheme& scheme, const LosoCase& c,
                             const cv::Mat& neutral_photo, const shape::Shape& neutral_shape,
                             const cv::Mat& real_photo, const shape::Shape& real_shape,
                             const SynthesisOptions& synthesis = {},
                             const TextureRequest* texture = nullptr);

struct ScoredCase {
  LosoCase c;
  ApplyOptions mu;
  ImageScore image;
  std::string error;  // why the photos could not be scored (the landmark figures stand)
  // Its place among the `places` cases of the whole evaluation (all subjects): the order of one
  // run, by which the cases of a sharded run (holds_subject) merge.
  int place = 0, places = 0;
};

struct WarpEvaluationOptions {
  LosoOptions loso;  // loso.apply is set per mu
  // The learned textures applied (kNone: the paper's geometry alone, no mouth fill). Held out
  // with the landmarks: in leave-one-subject-out they are learned without the subject's photos.
  TextureMode texture = TextureMode::kAll;
  TextureLearnOptions texture_learning;
  bool eye_skin = true;  // the finer mesh around the eyes (SynthesisOptions::eye_skin)
  std::vector<ApplyOptions> mu = {ApplyOptions{}};
  int threads = 0;  // 0: all cores
  // Which held-out subjects to warp and score (null: all): a part of a sharded run. The others
  // still teach the tables and textures, so a case scores as in a run of all subjects.
  std::function<bool(const std::string& subject)> holds_subject;
  // Leave one subject out: the landmarks the tables and textures learn from, the evaluated set's
  // samples in its order (null: the set's own); the held-out subject is scored on the set's.
  const std::vector<LabelledShape>* learn_from = nullptr;
};

// `table` null: leave one subject out (learn on the others); else the table on every subject.
// `images[i]` is the photo of `set[i]`. Photos that cannot be read or scored are reported in the
// case's error, never fatal.
std::vector<ScoredCase> evaluate_warps(const shape::Scheme& scheme,
                                       const std::vector<LabelledShape>& set,
                                       const std::vector<std::string>& images,
                                       const FapTable* table, const WarpEvaluationOptions& options,
                                       const ProgressFn& progress = nullptr);

// Means per (expression, mu): landmark errors over every case, image figures over the scored ones.
// A 95% interval.
struct Interval {
  double low = 0, high = 0;
};

// The figures of one (expression, mu): means over the cases, their spread (sample standard
// deviation over the cases) and 95% intervals of the ratios to no change (percentile bootstrap
// over the cases, 2000 resamples from a fixed seed: the same cases give the same interval).
struct WarpSummary {
  std::string expression;
  ApplyOptions mu;
  int cases = 0, scored = 0, foldovers = 0;
  int limited_cases = 0;  // cases in which the fold limit held points back
  std::map<std::string, double> error, baseline;
  std::map<std::string, double> error_sd;    // per region
  std::map<std::string, Interval> ratio_ci;  // of mean error / mean baseline, per region
  double ssim = 0, ssim_baseline = 0, psnr = 0, psnr_baseline = 0;
  double lower_mad = 0, lower_mad_baseline = 0, lower_ssim = 0, lower_ssim_baseline = 0;
  double lower_mad_sd = 0;
  Interval lower_mad_ratio_ci;  // of mean lower_mad / mean lower_mad_baseline
  double eyes_mad = 0, eyes_mad_baseline = 0;
  Interval eyes_mad_ratio_ci;                           // of mean eyes_mad / mean eyes_mad_baseline
  std::array<double, 2> eye_mad{}, eye_mad_baseline{};  // each eye alone, as in ImageScore
};

// The 95% percentile-bootstrap interval of sum(a) / sum(b) over resampled indices (pairs kept
// together); {0, 0} for fewer than 2 pairs. Deterministic.
Interval bootstrap_ratio_interval(const std::vector<double>& a, const std::vector<double>& b);
// Sorted by expression, then mu_x, then mu_y.
std::vector<WarpSummary> summarise_warps(const std::vector<ScoredCase>& cases,
                                         const std::vector<std::string>& regions);

}  // namespace mien::fap
