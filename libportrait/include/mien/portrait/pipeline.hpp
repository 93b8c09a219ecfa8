// The main job for one neutral photo: its landmarks (given, or found with the ASM), the landmarks
// of every asked expression (eq 8), the expression photos (mesh and piecewise-affine warp,
// eq 9-11) and their portraits (eq 14). Thread-safety: a Pipeline owns a face detector, so run()
// is not thread-safe; use one Pipeline per thread. The portraits of one photo are made on
// `threads` workers.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mien/fap/fap_table.hpp"
#include "mien/fap/mu.hpp"
#include "mien/fap/synthesis.hpp"
#include "mien/shape/landmarker.hpp"
#include "mien/stylize/portrait_filter.hpp"

namespace mien::portrait {

struct PipelineOptions {
  std::vector<std::string> expressions = {"happy", "sad", "surprised"};  // normalised names
  fap::ApplyOptions mu;
  fap::SynthesisOptions synthesis;
  // The table's learned textures to apply; kNone is the paper's geometry alone (no mouth fill).
  fap::TextureMode texture = fap::TextureMode::kAll;
  bool stylize = true;  // false: expression photos only
  stylize::PortraitOptions portrait;
  // The landmarks are fitted from three start sizes (the detector's box, and it scaled by 0.8 and
  // 1.25 about its centre; the fit with the lowest profile cost kept): on the HELEN validation
  // split the failures at NME 0.08 fall from 7.9% to 4.9%, on the held-out test split from 8.0%
  // to 5.7% (models/README.md, 2026-12-22), for about four times a fit's time (8 -> 30 ms a
  // face), and one failed fit spoils every expression of the photo. A fit that looks unlike a
  // face also gets the detector's later passes (LocateOptions' second opinion, on by default).
  shape::LocateOptions locate = [] {
    shape::LocateOptions o;
    o.fit.start_scales = {0.8, 1.25};
    return o;
  }();
  int threads = 1;
};

// One column of the result: neutral first, then the expressions in the order asked.
struct Frame {
  std::string name;
  cv::Mat photo, portrait;  // portrait: empty without stylize
  shape::Shape shape;
  int folded = 0;  // triangles the requested expression would have folded
  std::vector<std::pair<int, double>> limited;  // points the fold limit held back, fraction made
  int ratio_pixels = 0;                         // pixels the expression's ratio image changed
  fap::MouthFill mouth;                         // what the opened-mouth fill did
  bool eye_skin = false;  // warped through the finer mesh around the eyes (eye_skin.hpp)
};

struct PipelineResult {
  std::vector<Frame> frames;
  std::string landmarks;                     // where the neutral landmarks came from
  std::vector<std::string> warnings;         // "stage: reason", for what did not stop the photo
  std::vector<std::string> mean_face_units;  // FAPU taken from the table's mean face (closed eyes)
  std::vector<std::string> solver_failures;  // "name: reason": portraits whose solve failed
  double landmarks_ms = 0, expressions_ms = 0, portraits_ms = 0;
};

// A failure of one stage for one photo ("landmarks", "mesh", "stylize", ...).
class StageError : public std::runtime_error {
 public:
  StageError(const std::string& stage, const std::string& reason)
      : std::runtime_error(stage + ": " + reason), stage_(stage) {}
  const std::string& stage() const { return stage_; }

 private:
  std::string stage_;
};

class Pipeline {
 public:
  // `model` may be null when every run() is given its landmarks. Throws InvalidArgument for an
  // expression the table lacks, "neutral" among the expressions, a model whose scheme is not the
  // table's, or invalid options.
  Pipeline(const fap::FapTable& table, const shape::AsmModel* model, PipelineOptions options);
  ~Pipeline();

  // `photo`: 8-bit BGR. Throws StageError.
  PipelineResult run(const cv::Mat& photo, const std::optional<shape::Shape>& landmarks = {});

  const PipelineOptions& options() const { return options_; }
  const fap::FapTable& table() const { return table_; }

 private:
  shape::Shape find_landmarks(const cv::Mat& photo, PipelineResult& result);
  void make_expressions(const cv::Mat& photo, PipelineResult& result) const;
  void make_portraits(PipelineResult& result) const;

  const fap::FapTable& table_;
  const shape::AsmModel* model_;
  PipelineOptions options_;
  std::unique_ptr<shape::FaceDetector> detector_;
};

// The square of 1.8 times the landmarks' box around the face, inside the image: what Figure 4
// shows of each photo.
cv::Rect face_crop(const shape::Shape& neutral, cv::Size image);

}  // namespace mien::portrait
