// The search and the training both run on a crop of the image rescaled so that the face has a
// fixed size (ProfileOptions::face_rms_px) and, optionally, rotated so that the face is upright
// (its outer eye corners level): profile models are then independent of photo size and head roll.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <opencv2/core/mat.hpp>
#include <vector>

#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"
#include "mien/shape/similarity.hpp"

namespace mien::shape {

struct WorkingFrame {
  Similarity to_frame;  // image coordinates -> working coordinates
  double scale = 1.0;   // working pixels per image pixel
  cv::Size size;        // the crop's size in working pixels
  cv::Mat image;        // CV_32F grey crop at the working resolution (empty until rendered)

  Shape to_working(const Shape& s) const { return to_frame.apply(s); }
  Shape to_image(const Shape& s) const { return to_frame.inverse().apply(s); }
};

// A crop around `estimate` (its box grown by `margin` times its larger side on every side),
// rescaled so that the estimate's RMS radius becomes face_rms_px and rotated by -roll (radians).
// `gray` is 8-bit. With reach_px >= 0 only the part of that crop within reach_px working pixels
// of the estimate's bounding box is made (to_frame then maps to that part's pixels): for callers
// that read the frame only near the points.
WorkingFrame make_working_frame(const cv::Mat& gray, const Shape& estimate, double face_rms_px,
                                double roll = 0.0, double margin = 0.35, int reach_px = -1);

// The pixels [begin, end) of row y of a frame.
struct PixelSpan {
  int y = 0, begin = 0, end = 0;
};

// make_working_frame in steps, for callers that read only some of the frame's pixels or make
// many frames of one face: the frame's placement (to_frame, scale, size; no image), the photo
// around it smoothed and reduced for its scale (its source), then its image from that source,
// every pixel of it or only the spans' (the rest zero). A pixel has the same value either way:
// each is sampled on its own (bilinear), not from its neighbours' samples.
WorkingFrame place_working_frame(const cv::Mat& gray, const Shape& estimate, double face_rms_px,
                                 double roll = 0.0, double margin = 0.35, int reach_px = -1);

struct FrameSource {
  cv::Mat region;              // CV_32F: the photo's pixels in image_rect, smoothed and reduced
  Similarity region_to_image;  // region pixel -> image coordinates
  cv::Rect image_rect;         // the photo's pixels it was made from
  cv::Size photo_size;
  double scale = 0.0;  // the working pixels per image pixel it was smoothed and reduced for
};
FrameSource frame_source(const cv::Mat& gray, const WorkingFrame& placement);
// Whether `source` holds every photo pixel that a frame of its own would be made from and was
// reduced for the frame's scale within a quarter: a frame placed near the source's (the next
// stage of a cascade) may then sample it, smoothed for the source's scale instead of its own.
// An empty source holds nothing.
bool holds(const FrameSource& source, const WorkingFrame& frame);
void render_working_frame(const FrameSource& source, WorkingFrame& frame,
                          const std::vector<PixelSpan>* spans = nullptr);
// Both steps: the frame's own source, then its image.
void render_working_frame(const cv::Mat& gray, WorkingFrame& frame,
                          const std::vector<PixelSpan>* spans = nullptr);

// The spans that cover the rectangles (clipped to `size`), each pixel once: per row, the
// rectangles' column ranges merged where they touch or overlap.
std::vector<PixelSpan> spans_covering(std::vector<cv::Rect> rectangles, cv::Size size);

// The head roll of a shape: the angle of the line through its outer eye corners (0 when the scheme
// names none).
double eye_roll(const Shape& s, const Scheme& scheme);

}  // namespace mien::shape
