#include "mien/portrait/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "mien/core/error.hpp"
#include "mien/core/parallel.hpp"
#include "mien/fap/texture_apply.hpp"

namespace mien::portrait {
namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

Pipeline::Pipeline(const fap::FapTable& table, const shape::AsmModel* model,
                   PipelineOptions options)
    : table_(table), model_(model), options_(std::move(options)) {
  options_.mu.validate();
  options_.locate.fit.validate();
  if (options_.stylize) options_.portrait.validate();
  for (const auto& e : options_.expressions) {
    if (e == "neutral") throw InvalidArgument("expressions: neutral is always made");
    table_.find(e);  // throws, naming the table's expressions
  }
  if (model_) {
    if (model_->scheme.name != table_.scheme.name) {
      throw InvalidArgument("the FAP table's scheme is " + table_.scheme.name +
                            ", the model's is " + model_->scheme.name);
    }
    detector_ = std::make_unique<shape::FaceDetector>(model_->detector);
  }
}

Pipeline::~Pipeline() = default;

shape::Shape Pipeline::find_landmarks(const cv::Mat& photo, PipelineResult& result) {
  if (!model_) throw StageError("landmarks", "no landmarks given and no ASM model to find them");
  cv::Mat gray;
  cv::cvtColor(photo, gray, cv::COLOR_BGR2GRAY);
  const auto located = shape::locate_landmarks(*model_, *detector_, gray, options_.locate);
  if (!located.fit) throw StageError("landmarks", located.failure);
  result.landmarks = "fitted (" + std::to_string(located.n_faces) + " face" +
                     (located.n_faces == 1   ? ")"
                      : located.rejected > 0 ? "s, the largest that fits like a face used)"
                                             : "s, the largest used)");
  return located.fit->shape;
}

void Pipeline::make_expressions(const cv::Mat& photo, PipelineResult& result) const {
  const shape::Shape neutral = result.frames.front().shape;  // a copy: frames grows below
  std::vector<std::string> borrowed;  // the same for every expression: the face's units
  for (const auto& e : options_.expressions) {
    borrowed.clear();
    const shape::Shape target =
        fap::apply_expression(table_, table_.find(e), neutral, options_.mu, &borrowed);
    const fap::TextureRequest texture =
        fap::texture_request(table_, e, options_.mu, options_.texture);
    fap::SynthesisOptions synthesis = options_.synthesis;
    if (options_.texture == fap::TextureMode::kNone) synthesis.fill_mouth = false;
    const auto s =
        fap::synthesise_expression(photo, table_.scheme, neutral, target, synthesis, &texture);
    Frame f{
        e,       s.image,   cv::Mat(), s.shape, s.folded, fap::limited_points(s), s.ratio_pixels,
        s.mouth, s.eye_skin};
    if (!f.limited.empty()) {
      std::ostringstream w;
      w << "mesh: " << e << ": " << s.folded << " triangle(s) would fold over; " << f.limited.size()
        << " point(s) held back, the most to " << std::setprecision(3) << s.step
        << " of its move; the rest of the face moves in full";
      result.warnings.push_back(w.str());
    }
    result.frames.push_back(std::move(f));
  }
  // The method takes a neutral face: one whose mouth is open or shows its teeth (a smile) gets
  // each expression on top of its own, and says so.
  if (std::any_of(result.frames.begin() + 1, result.frames.end(),
                  [](const Frame& f) { return f.mouth.own_teeth || f.mouth.own_interior; }))
    result.warnings.push_back(
        "expressions: the photo's mouth is open or shows its teeth (not a neutral face?): each "
        "expression is added to the face's own");
  result.mean_face_units = borrowed;
  if (!borrowed.empty()) {
    std::string names;
    for (const auto& b : borrowed) names += (names.empty() ? "" : ", ") + b;
    result.warnings.push_back("expressions: the face's " + names + " under " +
                              format_number(fap::kMinOwnUnitShare) +
                              " of the mean face's (closed eyes?): the mean face's used");
  }
}

void Pipeline::make_portraits(PipelineResult& result) const {
  std::vector<std::string> failures(result.frames.size());
  parallel_for(int(result.frames.size()), options_.threads, [&](int i) {
    Frame& f = result.frames[i];
    const auto r = stylize::stylize(f.photo, options_.portrait);
    f.portrait = r.image;
    if (!r.solve.converged) {
      std::ostringstream w;
      w << f.name << ": the solver did not converge (" << r.solve.iterations
        << " iterations, relative residual " << r.solve.relative_residual << ")";
      failures[i] = w.str();
    }
  });
  for (auto& f : failures)
    if (!f.empty()) result.solver_failures.push_back(std::move(f));
}

PipelineResult Pipeline::run(const cv::Mat& photo, const std::optional<shape::Shape>& landmarks) {
  PipelineResult result;
  auto start = std::chrono::steady_clock::now();
  shape::Shape neutral;
  if (landmarks) {
    if (landmarks->size() != table_.scheme.n_points)
      throw StageError("landmarks", "the landmarks have " + std::to_string(landmarks->size()) +
                                        " points, the table's scheme " +
                                        std::to_string(table_.scheme.n_points));
    neutral = *landmarks;
    const cv::Rect2d box = neutral.bounding_box();
    if (!neutral.all_finite() || (box & cv::Rect2d(0, 0, photo.cols, photo.rows)).area() <= 0)
      throw StageError("landmarks", "the landmarks lie outside the photo");
  } else {
    neutral = find_landmarks(photo, result);
  }
  Frame neutral_frame;
  neutral_frame.name = "neutral";
  neutral_frame.photo = photo;
  neutral_frame.shape = neutral;
  result.frames.push_back(std::move(neutral_frame));
  result.landmarks_ms = ms_since(start);
  start = std::chrono::steady_clock::now();
  try {
    make_expressions(photo, result);
  } catch (const std::exception& e) {
    throw StageError("expressions", e.what());
  }
  result.expressions_ms = ms_since(start);
  start = std::chrono::steady_clock::now();
  if (options_.stylize) make_portraits(result);
  result.portraits_ms = ms_since(start);
  return result;
}

cv::Rect face_crop(const shape::Shape& neutral, cv::Size image) {
  const cv::Rect2d lm = neutral.bounding_box();
  const double side = 1.8 * std::max(lm.width, lm.height);
  return cv::Rect(int(lm.x + lm.width / 2 - side / 2), int(lm.y + lm.height / 2 - side / 2),
                  int(side), int(side)) &
         cv::Rect(0, 0, image.width, image.height);
}

}  // namespace mien::portrait
