#include "mien/fap/texture.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <string>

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

namespace {

// The mean colour of `photo` over the convex hull of `face` (what face_luma takes the luma of).
cv::Scalar face_colour(const cv::Mat& photo, const shape::Shape& face, const char* who) {
  if (photo.empty() || face.empty())
    throw InvalidArgument(std::string(who) + ": empty photo or face");
  std::vector<cv::Point> pts, hull;
  for (int i = 0; i < face.size(); ++i)
    pts.emplace_back(int(std::clamp(face.x(i), -1e6, 1e6)), int(std::clamp(face.y(i), -1e6, 1e6)));
  cv::convexHull(pts, hull);
  const cv::Rect box = cv::boundingRect(hull) & cv::Rect(0, 0, photo.cols, photo.rows);
  if (box.area() == 0)
    throw InvalidArgument(std::string(who) + ": the face lies outside the photo");
  cv::Mat mask(box.size(), CV_8U, cv::Scalar(0));
  for (auto& p : hull) p -= box.tl();
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  return cv::mean(photo(box), mask);
}

}  // namespace

double face_luma(const cv::Mat& photo, const shape::Shape& face) {
  const cv::Scalar m = face_colour(photo, face, "face_luma");
  return photo.channels() >= 3 ? 0.114 * m[0] + 0.587 * m[1] + 0.299 * m[2] : m[0];
}

namespace {

// The grey values inside the scheme's eye contours, with their pixels' places.
void eye_pixels(const cv::Mat& grey, const shape::Scheme& scheme, const shape::Shape& face,
                const char* who, std::vector<uchar>& values, std::vector<cv::Point>& places) {
  for (const auto& c : scheme.contours) {
    if (c.name != "right_eye" && c.name != "left_eye") continue;
    std::vector<cv::Point> poly;
    for (int i : c.points) {
      if (i < 0 || i >= face.size())
        throw InvalidArgument(std::string(who) + ": the scheme does not fit the face");
      poly.emplace_back(int(std::clamp(face.x(i), -1e6, 1e6)),
                        int(std::clamp(face.y(i), -1e6, 1e6)));
    }
    const cv::Rect box = cv::boundingRect(poly) & cv::Rect(0, 0, grey.cols, grey.rows);
    if (box.area() == 0) continue;
    cv::Mat mask(box.size(), CV_8U, cv::Scalar(0));
    for (auto& p : poly) p -= box.tl();
    cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(255));
    for (int y = 0; y < box.height; ++y)
      for (int x = 0; x < box.width; ++x)
        if (mask.at<uchar>(y, x)) {
          values.push_back(grey.at<uchar>(y + box.y, x + box.x));
          places.emplace_back(x + box.x, y + box.y);
        }
  }
}

cv::Mat grey_of(const cv::Mat& photo) {
  if (photo.channels() < 3) return photo;
  cv::Mat grey;
  cv::cvtColor(photo, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

// The 80th percentile of `values` (not empty).
uchar upper_fifth(std::vector<uchar> values) {
  const auto k = values.begin() + std::ptrdiff_t(0.8 * double(values.size() - 1));
  std::nth_element(values.begin(), k, values.end());
  return *k;
}

}  // namespace

double eye_white_luma(const cv::Mat& photo, const shape::Scheme& scheme, const shape::Shape& face) {
  if (photo.empty() || face.empty()) throw InvalidArgument("eye_white_luma: empty photo or face");
  std::vector<uchar> values;
  std::vector<cv::Point> places;
  eye_pixels(grey_of(photo), scheme, face, "eye_white_luma", values, places);
  if (values.size() < 12) return face_luma(photo, face);
  return double(upper_fifth(values));
}

cv::Scalar eye_white_colour(const cv::Mat& photo, const shape::Scheme& scheme,
                            const shape::Shape& face) {
  if (photo.empty() || face.empty()) throw InvalidArgument("eye_white_colour: empty photo or face");
  std::vector<uchar> values;
  std::vector<cv::Point> places;
  eye_pixels(grey_of(photo), scheme, face, "eye_white_colour", values, places);
  if (values.size() < 12) {
    const cv::Scalar m = face_colour(photo, face, "eye_white_colour");
    return photo.channels() < 3 ? cv::Scalar(m[0], m[0], m[0]) : m;
  }
  const uchar threshold = upper_fifth(values);
  std::vector<cv::Vec3d> bright;
  for (size_t k = 0; k < values.size(); ++k) {
    if (values[k] < threshold) continue;
    const cv::Point& p = places[k];
    if (photo.channels() >= 3) {
      const cv::Vec3b& v = photo.at<cv::Vec3b>(p);
      bright.emplace_back(v[0], v[1], v[2]);
    } else {
      const double g = photo.at<uchar>(p);
      bright.emplace_back(g, g, g);
    }
  }
  // Of the brightest fifth, the less colourful half: a light iris (blue, grey-green) is as light
  // as the whites of a small or shadowed eye and would give the teeth its colour (lavender teeth
  // on a blue-eyed child, HELEN 1063957157_1); the sclera and the catchlights are nearly grey.
  const auto chroma = [](const cv::Vec3d& v) {
    return std::max({v[0], v[1], v[2]}) - std::min({v[0], v[1], v[2]});
  };
  std::vector<double> chromas;
  for (const cv::Vec3d& v : bright) chromas.push_back(chroma(v));
  const auto middle = chromas.begin() + std::ptrdiff_t((chromas.size() - 1) / 2);
  std::nth_element(chromas.begin(), middle, chromas.end());
  cv::Vec3d sum(0, 0, 0);
  int n = 0;
  for (const cv::Vec3d& v : bright)
    if (chroma(v) <= *middle) sum += v, ++n;
  return cv::Scalar(sum[0] / n, sum[1] / n, sum[2] / n);
}

cv::Scalar interior_reference_colour(InteriorReference reference, const cv::Mat& photo,
                                     const shape::Scheme& scheme, const shape::Shape& face) {
  if (reference == InteriorReference::kEyeWhiteColour) return eye_white_colour(photo, scheme, face);
  const double l = reference == InteriorReference::kEyeWhites ? eye_white_luma(photo, scheme, face)
                                                              : face_luma(photo, face);
  return cv::Scalar(l, l, l);
}

}  // namespace mien::fap
