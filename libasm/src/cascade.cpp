#include "mien/shape/cascade.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "cascade_stage.hpp"
#include "descriptor_square.hpp"
#include "mien/core/error.hpp"

namespace mien::shape {

void CascadeOptions::validate() const {
  const char* w = "CascadeOptions";
  check(stages >= 0 && stages <= 10, w, "stages", stages, "0..10");
  check(face_rms_px >= 10.0 && face_rms_px <= 500.0, w, "face_rms_px", face_rms_px, "10..500");
  check(!cell_px.empty(), w, "cell_px", 0, "at least one cell size");
  for (int c : cell_px) check(c >= 2 && c <= 64, w, "cell_px", c, "2..64");
  check(!grid.empty(), w, "grid", 0, "at least one grid");
  for (int g : grid) check(g >= 1 && g <= 6, w, "grid", g, "1..6");
  check(starts >= 1 && starts <= 100, w, "starts", starts, "1..100");
  check(jitter_shift >= 0 && jitter_shift <= 0.5, w, "jitter_shift", jitter_shift, "0..0.5");
  check(jitter_scale >= 0 && jitter_scale <= 0.5, w, "jitter_scale", jitter_scale, "0..0.5");
  check(jitter_roll >= 0 && jitter_roll <= 0.5, w, "jitter_roll", jitter_roll, "0..0.5");
  check(regularisation > 0 && regularisation <= 1e3, w, "regularisation", regularisation,
        "(0, 1000]");
  check(affine_copies >= 0 && affine_copies <= 10, w, "affine_copies", affine_copies, "0..10");
  check(affine_jitter >= 0 && affine_jitter <= 0.3, w, "affine_jitter", affine_jitter, "0..0.3");
  check(local_stages >= 0 && local_stages <= stages, w, "local_stages", local_stages, "0..stages");
  check(local_reach >= 0 && local_reach <= 8, w, "local_reach", local_reach, "0..8");
}

void cascade_features(const FeatureImage& f, const Shape& working, Eigen::VectorXf& out, int grid) {
  const int cell = f.cell, w = f.cells.cols / kHogBins, h = f.cells.rows;
  const int per_point = cascade_point_features(grid), half = grid * cell / 2;
  out.resize(working.size() * per_point);
  for (int p = 0; p < working.size(); ++p) {
    float* o = out.data() + p * per_point;
    // A point far outside the frame (or not finite) reads empty cells, without an overflowing cast.
    const bool near = std::fabs(working.x(p)) < 1e6 && std::fabs(working.y(p)) < 1e6;
    const int x0 = near ? int(std::lround(working.x(p))) - half : -4 * w;
    const int y0 = near ? int(std::lround(working.y(p))) - half : -4 * h;
    for (int cy = 0; cy < grid; ++cy)
      for (int cx = 0; cx < grid; ++cx, o += kHogBins) {
        const int xa = x0 + cx * cell, ya = y0 + cy * cell;
        const bool in = xa >= 0 && xa < w && ya >= 0 && ya < h;
        const float* v = in ? f.cells.ptr<float>(ya) + xa * kHogBins : nullptr;
        for (int b = 0; b < kHogBins; ++b) o[b] = in ? v[b] : 0.f;
      }
    detail::sift_normalise(out.data() + p * per_point, per_point);
  }
}

namespace {

// The top-left pixel of cell (cx, cy) of point p's grid x grid cells, centred on the point (for
// grid 2 as cascade_features places them); false when it is outside the w x h frame (the cell
// reads as empty) or the point is far off or not finite.
bool cell_origin(const Shape& working, int p, int cx, int cy, int cell, int grid, int w, int h,
                 int& xa, int& ya) {
  if (!(std::fabs(working.x(p)) < 1e6 && std::fabs(working.y(p)) < 1e6)) return false;
  const int half = grid * cell / 2;
  xa = int(std::lround(working.x(p))) - half + cx * cell;
  ya = int(std::lround(working.y(p))) - half + cy * cell;
  return xa >= 0 && xa < w && ya >= 0 && ya < h;
}

// One cell's orientation histogram from the split bins. Each pixel adds to its two bins only:
// the sums of orientation_bins' image, whose other six bins per pixel are zeros (a quarter of
// the additions, no 8-bin image), in double and rounded to float, up to the order they are added
// in: four running sums (lower and upper shares, even and odd pixels), so that neighbouring
// pixels in one bin do not wait on each other's addition (a cascade run 1.86 -> 1.57 ms on one
// core).
class CellHistogram {
 public:
  void clear() { std::fill(&sums_[0][0], &sums_[0][0] + 4 * kHogBins, 0.0); }
  void add_row(const detail::SplitBins& bins, int row, int begin, int end) {
    const uchar* lower = bins.lower.ptr<uchar>(row);
    const float* lo = bins.lower_part.ptr<float>(row);
    const float* up = bins.upper_part.ptr<float>(row);
    int i = begin;
    for (; i + 1 < end; i += 2) {
      sums_[0][lower[i]] += lo[i];
      sums_[1][lower[i]] += up[i];
      sums_[2][lower[i + 1]] += lo[i + 1];
      sums_[3][lower[i + 1]] += up[i + 1];
    }
    if (i < end) {
      sums_[0][lower[i]] += lo[i];
      sums_[1][lower[i]] += up[i];
    }
  }
  void write(float* out) const {
    for (int b = 0; b < kHogBins; ++b) {
      const int below = (b + kHogBins - 1) % kHogBins;  // whose upper share falls in b
      out[b] = float((sums_[0][b] + sums_[2][b]) + (sums_[1][below] + sums_[3][below]));
    }
  }

 private:
  double sums_[4][kHogBins];  // lower even, upper even, lower odd, upper odd
};

}  // namespace

// Only the pixels the points' cells cover get gradients and orientation bins, and each cell is
// summed where it lies (in double, as cv::boxFilter sums a float image, then rounded to float),
// where prepare_hog filters every pixel of the frame for every cell position (61% of a cascade
// fit before, by callgrind; a fit now takes 0.28 of the instructions, 2026-12-17). The Sobel
// filter of the covered region reads its neighbours in the frame, as on the whole frame.
void frame_cascade_features(const cv::Mat& frame, int cell, int grid, const Shape& working,
                            Eigen::VectorXf& out) {
  const int w = frame.cols, h = frame.rows, per_point = cascade_point_features(grid);
  int x0 = w, y0 = h, x1 = 0, y1 = 0, xa = 0, ya = 0;
  for (int p = 0; p < working.size(); ++p)
    for (int cy = 0; cy < grid; ++cy)
      for (int cx = 0; cx < grid; ++cx)
        if (cell_origin(working, p, cx, cy, cell, grid, w, h, xa, ya)) {
          x0 = std::min(x0, xa), y0 = std::min(y0, ya);
          x1 = std::max(x1, std::min(xa + cell, w)), y1 = std::max(y1, std::min(ya + cell, h));
        }
  out.setZero(working.size() * per_point);
  detail::SplitBins bins;
  if (x1 > x0) {
    FeatureImage g;
    detail::gradients(frame(cv::Rect(x0, y0, x1 - x0, y1 - y0)), g);
    bins = detail::split_bins(g.gx, g.gy);
  }
  CellHistogram histogram;
  for (int p = 0; p < working.size(); ++p) {
    float* o = out.data() + p * per_point;
    for (int cy = 0; cy < grid; ++cy)
      for (int cx = 0; cx < grid; ++cx, o += kHogBins) {
        if (!cell_origin(working, p, cx, cy, cell, grid, w, h, xa, ya)) continue;
        histogram.clear();
        for (int y = ya; y < std::min(ya + cell, h); ++y)
          histogram.add_row(bins, y - y0, xa - x0, std::min(xa + cell, w) - x0);
        histogram.write(o);
      }
    detail::sift_normalise(out.data() + p * per_point, per_point);
  }
}

std::vector<PixelSpan> cascade_cell_spans(const Shape& working, int cell, int grid, cv::Size size) {
  std::vector<cv::Rect> around;
  around.reserve(working.size());
  int xa = 0, ya = 0;
  for (int p = 0; p < working.size(); ++p) {
    cv::Rect cells;
    for (int cy = 0; cy < grid; ++cy)
      for (int cx = 0; cx < grid; ++cx)
        if (cell_origin(working, p, cx, cy, cell, grid, size.width, size.height, xa, ya))
          cells |= cv::Rect(xa, ya, cell, cell);
    if (!cells.empty())
      around.emplace_back(cells.x - 1, cells.y - 1, cells.width + 2, cells.height + 2);
  }
  return spans_covering(std::move(around), size);
}

namespace detail {

namespace {

double frame_roll(const AsmModel& model, const Shape& estimate) {
  return model.profiles.options.upright ? eye_roll(estimate, model.scheme) : 0.0;
}

}  // namespace

FrameSource run_source(const AsmModel& model, double face_rms_px, const cv::Mat& gray,
                       const Shape& start) {
  return frame_source(
      gray, place_working_frame(gray, start, face_rms_px, frame_roll(model, start), 0.35));
}

StageInput stage_input(const AsmModel& model, double face_rms_px, const cv::Mat& gray,
                       const Shape& estimate, int cell, int grid, FrameSource& source,
                       bool* remade) {
  const double roll = frame_roll(model, estimate);
  // The features read the frame only within the cells around the points (plus the gradient's
  // pixel and a rounding): the whole crop is about twice those pixels (2026-12-22).
  const int cell_px = hog_cell_size(2 * cell), reach = grid * cell_px / 2 + 2;
  WorkingFrame frame = place_working_frame(gray, estimate, face_rms_px, roll, 0.35, reach);
  StageInput in;
  in.to_frame = frame.to_frame;
  in.working = frame.to_working(estimate);
  // Only the cells' pixels are sampled: about half the crop (2026-12-22).
  const std::vector<PixelSpan> spans = cascade_cell_spans(in.working, cell_px, grid, frame.size);
  const bool remake = !holds(source, frame);
  if (remake) source = run_source(model, face_rms_px, gray, estimate);
  if (remade != nullptr) *remade = remake;
  render_working_frame(source, frame, &spans);
  Eigen::VectorXf features;
  frame_cascade_features(frame.image, cell_px, grid, in.working, features);
  in.features.resize(features.size() + 1);
  in.features << features, 1.f;
  return in;
}

Shape apply_update(const AsmModel& model, const Eigen::MatrixXf& basis, const StageInput& in,
                   const Eigen::VectorXf& coefficients) {
  const Eigen::VectorXd move = (basis * coefficients).cast<double>();
  Eigen::VectorXd moved = in.working.as_vector() + move;
  const Shape image = in.to_frame.inverse().apply(Shape::from_vector(moved));
  const ShapeModel& sm = model.shape_model;
  const ClassicFit c = fit_shape_classic(sm, image, sm.bounds(BoundRule::kThreeSigma));
  return c.pose.apply(sm.reconstruct(c.b));
}

void local_features(const Eigen::VectorXf& all, int p, int n, int per_point, int reach,
                    Eigen::VectorXf& out) {
  out.resize((2 * reach + 1) * per_point + 1);
  for (int k = -reach; k <= reach; ++k) {
    const int q = std::clamp(p + k, 0, n - 1);
    out.segment((k + reach) * per_point, per_point) = all.segment(q * per_point, per_point);
  }
  out(out.size() - 1) = 1.f;
}

Eigen::VectorXf local_move(const CascadeStage& stage, const StageInput& in, double face_rms_px) {
  const int n = in.working.size(), per_point = cascade_point_features(stage.grid);
  const float limit = float(kLocalMoveLimit * face_rms_px);
  Eigen::VectorXf move(2 * n), point;
  for (int p = 0; p < n; ++p) {
    local_features(in.features, p, n, per_point, stage.reach, point);
    Eigen::Vector2f m = stage.map.middleCols<2>(2 * p).transpose() * point;
    if (m.norm() > limit) m *= limit / m.norm();
    move.segment<2>(2 * p) = m;
  }
  return move;
}

// A local stage's moves are not projected onto the shape model: on the validation split
// (docs/design-notes.md) projecting them kept half of their gain, since the 98% model cannot
// hold the last pixels of a face.
Shape apply_stage(const AsmModel& model, const Eigen::MatrixXf& basis, const CascadeStage& stage,
                  const StageInput& in, double face_rms_px) {
  if (!stage.local) return apply_update(model, basis, in, stage.map.transpose() * in.features);
  const Eigen::VectorXd moved =
      in.working.as_vector() + local_move(stage, in, face_rms_px).cast<double>();
  return in.to_frame.inverse().apply(Shape::from_vector(moved));
}

Eigen::MatrixXf update_basis(const ShapeModel& sm) {
  const int n2 = int(sm.mean.size()), t = sm.n_modes();
  Eigen::MatrixXd span(n2, 4 + t);
  for (int i = 0; i < n2; ++i) {
    span(i, 0) = i % 2 == 0 ? 1.0 : 0.0;                         // x translation
    span(i, 1) = i % 2 == 1 ? 1.0 : 0.0;                         // y translation
    span(i, 2) = sm.mean(i);                                     // scale
    span(i, 3) = i % 2 == 0 ? -sm.mean(i + 1) : sm.mean(i - 1);  // rotation
  }
  span.rightCols(t) = sm.modes;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(span);
  return (qr.householderQ() * Eigen::MatrixXd::Identity(n2, 4 + t)).cast<float>();
}

}  // namespace detail

Shape run_cascade(const AsmModel& model, const cv::Mat& gray, const Shape& start) {
  FrameSource source;
  return run_cascade(model, gray, start, source);
}

namespace {

// The stages of the kinds asked for, in order, from `start`.
Shape run_stages(const AsmModel& model, const cv::Mat& gray, const Shape& start,
                 FrameSource& source, bool global, bool local) {
  if (model.cascade.empty()) throw InvalidArgument("run_cascade: the model has no cascade");
  Shape estimate = start;
  const double face_rms_px = model.cascade.options.face_rms_px;
  for (const CascadeStage& stage : model.cascade.stages) {
    if (!(stage.local ? local : global)) continue;
    const detail::StageInput in =
        detail::stage_input(model, face_rms_px, gray, estimate, stage.cell, stage.grid, source);
    estimate = detail::apply_stage(model, model.cascade.basis, stage, in, face_rms_px);
  }
  return estimate;
}

}  // namespace

Shape run_cascade(const AsmModel& model, const cv::Mat& gray, const Shape& start,
                  FrameSource& source, bool local_stages) {
  return run_stages(model, gray, start, source, true, local_stages);
}

Shape run_local_stages(const AsmModel& model, const cv::Mat& gray, const Shape& start,
                       FrameSource& source) {
  return run_stages(model, gray, start, source, false, true);
}

}  // namespace mien::shape
