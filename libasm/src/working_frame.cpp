#include "mien/shape/working_frame.hpp"

#include <opencv2/imgproc.hpp>

#include "mien/error.hpp"

namespace mien::shape {

// cv::resize maps pixel centres as x_dst = scale (x_src + 0.5) - 0.5.
Shape WorkingFrame::to_working(const Shape& s) const {
  Points p = s.points();
  p.col(0).array() = scale * (p.col(0).array() - origin.x + 0.5) - 0.5;
  p.col(1).array() = scale * (p.col(1).array() - origin.y + 0.5) - 0.5;
  return Shape(std::move(p));
}

Shape WorkingFrame::to_image(const Shape& s) const {
  Points p = s.points();
  p.col(0).array() = (p.col(0).array() + 0.5) / scale - 0.5 + origin.x;
  p.col(1).array() = (p.col(1).array() + 0.5) / scale - 0.5 + origin.y;
  return Shape(std::move(p));
}

WorkingFrame make_working_frame(const cv::Mat& gray, const Shape& estimate, double face_rms_px,
                                double margin) {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw InvalidArgument("make_working_frame: needs a non-empty 8-bit grey image");
  }
  const double rms = estimate.rms_radius();
  if (!(rms > 1e-3) || !estimate.all_finite()) {
    throw InvalidArgument("make_working_frame: degenerate estimate (RMS radius " +
                          std::to_string(rms) + ")");
  }
  const cv::Rect2d box = estimate.bounding_box();
  const double grow = margin * std::max(box.width, box.height);
  cv::Rect crop(cv::Point(int(std::floor(box.x - grow)), int(std::floor(box.y - grow))),
                cv::Point(int(std::ceil(box.x + box.width + grow)) + 1,
                          int(std::ceil(box.y + box.height + grow)) + 1));
  crop &= cv::Rect(0, 0, gray.cols, gray.rows);
  if (crop.width < 2 || crop.height < 2) {
    throw InvalidArgument("make_working_frame: the estimate lies outside the image");
  }
  WorkingFrame f;
  f.scale = face_rms_px / rms;
  f.origin = {double(crop.x), double(crop.y)};
  // With an empty dsize cv::resize keeps fx, fy as the exact coordinate scale.
  cv::Mat resized;
  cv::resize(gray(crop), resized, cv::Size(), f.scale, f.scale,
             f.scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
  resized.convertTo(f.image, CV_32F);
  return f;
}

}  // namespace mien::shape
