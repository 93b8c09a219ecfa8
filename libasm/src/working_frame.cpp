#include "mien/shape/working_frame.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "bilinear_span.hpp"
#include "mien/core/error.hpp"

namespace mien::shape {

namespace {

void check_grey(const cv::Mat& gray, const char* who) {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw InvalidArgument(std::string(who) + ": needs a non-empty 8-bit grey image");
  }
}

}  // namespace

double eye_roll(const Shape& s, const Scheme& scheme) {
  if (scheme.outer_eye_corners.size() != 2) return 0.0;
  const int a = scheme.outer_eye_corners[0], b = scheme.outer_eye_corners[1];
  if (a >= s.size() || b >= s.size()) return 0.0;
  return std::atan2(s.y(b) - s.y(a), s.x(b) - s.x(a));
}

WorkingFrame place_working_frame(const cv::Mat& gray, const Shape& estimate, double face_rms_px,
                                 double roll, double margin, int reach_px) {
  check_grey(gray, "place_working_frame");
  const double rms = estimate.rms_radius();
  if (!(rms > 1e-3) || !estimate.all_finite() || !std::isfinite(roll)) {
    throw InvalidArgument("place_working_frame: degenerate estimate (RMS radius " +
                          std::to_string(rms) + ")");
  }
  const cv::Rect2d box = estimate.bounding_box();
  if (box.x + box.width < 0 || box.y + box.height < 0 || box.x > gray.cols || box.y > gray.rows) {
    throw InvalidArgument("place_working_frame: the estimate lies outside the image");
  }
  WorkingFrame f;
  f.scale = face_rms_px / rms;
  // Rotate and scale about the origin, then shift the grown box of the estimate to (0, 0).
  f.to_frame = Similarity::from_scale_rotation(f.scale, -roll, 0.0, 0.0);
  const cv::Rect2d turned = f.to_frame.apply(estimate).bounding_box();
  const double grow = margin * std::max(turned.width, turned.height);
  f.to_frame.tx = -(turned.x - grow);
  f.to_frame.ty = -(turned.y - grow);
  cv::Size size(int(std::ceil(turned.width + 2 * grow)) + 1,
                int(std::ceil(turned.height + 2 * grow)) + 1);
  if (reach_px >= 0) {
    // The estimate's box starts at (grow, grow) in the crop: keep whole pixels of the crop
    // around it, so that the kept pixels are the crop's.
    const int x0 = std::max(0, int(std::floor(grow)) - reach_px);
    const int y0 = std::max(0, int(std::floor(grow)) - reach_px);
    const int x1 = std::min(size.width, int(std::ceil(grow + turned.width)) + reach_px + 1);
    const int y1 = std::min(size.height, int(std::ceil(grow + turned.height)) + reach_px + 1);
    f.to_frame.tx -= x0;
    f.to_frame.ty -= y0;
    size = cv::Size(x1 - x0, y1 - y0);
  }
  f.size = size;
  return f;
}

namespace {

// The photo's pixels a frame samples: the frame's corners mapped back, two pixels more, within
// the photo.
cv::Rect source_rect(const WorkingFrame& f, cv::Size photo) {
  const Similarity back = f.to_frame.inverse();
  cv::Rect2d box;
  for (const cv::Point2d corner :
       {cv::Point2d(0, 0), cv::Point2d(f.size.width, 0), cv::Point2d(0, f.size.height),
        cv::Point2d(f.size.width, f.size.height)}) {
    const Eigen::RowVector2d p = back.apply(Eigen::RowVector2d(corner.x, corner.y));
    const cv::Rect2d pt(p.x(), p.y(), 1, 1);
    box = box.area() == 0 ? pt : (box | pt);
  }
  return cv::Rect(cv::Point(int(std::floor(box.x)) - 2, int(std::floor(box.y)) - 2),
                  cv::Point(int(std::ceil(box.x + box.width)) + 2,
                            int(std::ceil(box.y + box.height)) + 2)) &
         cv::Rect(0, 0, photo.width, photo.height);
}

}  // namespace

FrameSource frame_source(const cv::Mat& gray, const WorkingFrame& f) {
  check_grey(gray, "frame_source");
  FrameSource source;
  source.image_rect = source_rect(f, gray.size());
  source.photo_size = gray.size();
  source.scale = f.scale;
  if (source.image_rect.empty())
    throw InvalidArgument("frame_source: the frame lies outside the image");
  const cv::Rect& src = source.image_rect;
  // Downscaling: smooth first so that the resampling does not alias (sigma of half a working
  // pixel in image pixels). A large reduction is done mostly by area averaging (cheap and
  // alias-free), down to twice the working resolution; the rest by blur and bilinear sampling.
  double pre = 1.0;  // region pixels per image pixel
  if (f.scale < 0.5) {
    pre = 2.0 * f.scale;
    cv::Mat small;
    cv::resize(gray(src), small, cv::Size(), pre, pre, cv::INTER_AREA);
    small.convertTo(source.region, CV_32F);
  } else {
    gray(src).convertTo(source.region, CV_32F);
  }
  const double rest = f.scale / pre;  // working pixels per region pixel
  if (rest < 1.0) cv::GaussianBlur(source.region, source.region, cv::Size(), 0.5 / rest);
  // Image p = src.tl + (q + 0.5) / pre - 0.5 for region pixel q (cv::resize's pixel-centre
  // convention).
  const double o = 0.5 / pre - 0.5;
  source.region_to_image = Similarity{1.0 / pre, 0.0, src.x + o, src.y + o};
  return source;
}

bool holds(const FrameSource& source, const WorkingFrame& f) {
  if (source.region.empty()) return false;
  // A source reduced for a much coarser scale blurs the frame; for a much finer one, aliases it.
  constexpr double kScaleTolerance = 1.25;
  const double ratio = f.scale / source.scale;
  if (!(ratio <= kScaleTolerance && ratio >= 1.0 / kScaleTolerance)) return false;
  const cv::Rect wanted = source_rect(f, source.photo_size);
  return !wanted.empty() && (wanted & source.image_rect) == wanted;
}

void render_working_frame(const FrameSource& source, WorkingFrame& f,
                          const std::vector<PixelSpan>* spans) {
  if (source.region.empty()) throw InvalidArgument("render_working_frame: an empty source");
  const cv::Size size = f.size;
  // Each frame pixel samples the region at frame_to_region of its own coordinates.
  const Similarity frame_to_region = (f.to_frame * source.region_to_image).inverse();
  const cv::Mat& region = source.region;
  f.image = cv::Mat(size, CV_32F, cv::Scalar(0));
  if (spans == nullptr) {
    for (int y = 0; y < size.height; ++y)
      detail::bilinear_span(region, frame_to_region, y, 0, size.width, f.image.ptr<float>(y));
  } else {
    for (const PixelSpan& s : *spans) {
      if (s.y < 0 || s.y >= size.height) continue;
      const int begin = std::max(s.begin, 0), end = std::min(s.end, size.width);
      detail::bilinear_span(region, frame_to_region, s.y, begin, end,
                            f.image.ptr<float>(s.y) + begin);
    }
  }
}

void render_working_frame(const cv::Mat& gray, WorkingFrame& f,
                          const std::vector<PixelSpan>* spans) {
  check_grey(gray, "render_working_frame");
  render_working_frame(frame_source(gray, f), f, spans);
}

WorkingFrame make_working_frame(const cv::Mat& gray, const Shape& estimate, double face_rms_px,
                                double roll, double margin, int reach_px) {
  WorkingFrame f = place_working_frame(gray, estimate, face_rms_px, roll, margin, reach_px);
  render_working_frame(gray, f);
  return f;
}

std::vector<PixelSpan> spans_covering(std::vector<cv::Rect> rectangles, cv::Size size) {
  const cv::Rect whole(0, 0, size.width, size.height);
  for (cv::Rect& r : rectangles) r &= whole;
  std::sort(rectangles.begin(), rectangles.end(),
            [](const cv::Rect& p, const cv::Rect& q) { return p.x < q.x; });
  // Taken by their left edges, each rectangle either extends its rows' last span or opens one.
  std::vector<PixelSpan> spans;
  std::vector<int> open(size.height, -1);  // the row's last span in `spans`, -1 none
  for (const cv::Rect& r : rectangles) {
    if (r.empty()) continue;
    for (int y = r.y; y < r.y + r.height; ++y) {
      if (open[y] >= 0 && spans[open[y]].end >= r.x) {
        spans[open[y]].end = std::max(spans[open[y]].end, r.x + r.width);
      } else {
        open[y] = int(spans.size());
        spans.push_back({y, r.x, r.x + r.width});
      }
    }
  }
  return spans;
}

}  // namespace mien::shape
