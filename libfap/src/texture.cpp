#include "mien/fap/texture.hpp"

#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"

namespace mien::fap {

std::vector<cv::Point2d> TextureFrame::to_pixels(const shape::Shape& s) const {
  std::vector<cv::Point2d> out;
  out.reserve(s.size());
  for (int i = 0; i < s.size(); ++i) out.emplace_back((s.x(i) - x0) * scale, (s.y(i) - y0) * scale);
  return out;
}

const ExpressionTexture* TextureModel::find(const std::string& name) const {
  for (const auto& e : expressions)
    if (e.name == name) return &e;
  return nullptr;
}

double face_luma(const cv::Mat& photo, const shape::Shape& face) {
  if (photo.empty() || face.empty()) throw InvalidArgument("face_luma: empty photo or face");
  std::vector<cv::Point> pts, hull;
  for (int i = 0; i < face.size(); ++i)
    pts.emplace_back(int(std::clamp(face.x(i), -1e6, 1e6)), int(std::clamp(face.y(i), -1e6, 1e6)));
  cv::convexHull(pts, hull);
  const cv::Rect box = cv::boundingRect(hull) & cv::Rect(0, 0, photo.cols, photo.rows);
  if (box.area() == 0) throw InvalidArgument("face_luma: the face lies outside the photo");
  cv::Mat mask(box.size(), CV_8U, cv::Scalar(0));
  for (auto& p : hull) p -= box.tl();
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  const cv::Scalar m = cv::mean(photo(box), mask);
  return photo.channels() >= 3 ? 0.114 * m[0] + 0.587 * m[1] + 0.299 * m[2] : m[0];
}

}  // namespace mien::fap
