// The neutral photo's mouth: its box, lip tone, and what it shows (neutral_mouth.hpp).
#include "neutral_mouth.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "lip_contours.hpp"
#include "mien/fap/texture.hpp"

namespace mien::fap::detail {
namespace {

// Inner lips enclosing at least this share of the outer lips' area are apart. On the HELEN
// validation split's closed mouths (true inner lips meeting) the shipped ASM's inner lips enclose
// a median 0.07 of it, 0.21 at the 90th percentile; 41 of the 45 faces it fits at 0.3 or more are
// open (at 0.4, 17 of 19, and most open smiles fall below: 2026-12-22).
constexpr double kOpenShareOfLips = 0.3;
// The lip tone is sampled this fraction of the way from the outer lip points to the mouth's
// centre (3x3 px each): lip even when teeth show.
constexpr double kLipToneInset = 0.15;
// An opening lighter than the lips by this (luma, 8-bit) where the teeth test finds some teeth
// (this share of its band, short of kTeethFraction) shows teeth.
constexpr double kLightInsideMargin = 20.0;
constexpr double kSomeTeeth = 0.02;

// An open neutral mouth's inside differs from the lip tone by more than this (BGR distance).
constexpr double kLipColourDistance = 40.0;
// Teeth are brighter than the lips: by more than this in luma (8-bit units).
constexpr double kTeethLumaMargin = 35.0;
// Teeth are brighter than the face's mean luma by more than this, and their colour spread
// (max - min channel) is at most this share of their brightest channel.
constexpr double kTeethOverFace = 10.0;
constexpr double kTeethMaxSaturation = 0.22;
// A neutral mouth with at least this fraction of teeth in the band between its lips (a share of
// the mouth's height either side of the inner-lip contour) is open.
constexpr double kTeethFraction = 0.2;
constexpr double kTeethBand = 0.15;

// Per-channel median of the masked pixels.
cv::Scalar median_colour(const cv::Mat& image, const cv::Mat& mask) {
  std::vector<std::vector<uchar>> values(image.channels());
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      if (!mask.at<uchar>(y, x)) continue;
      const uchar* px = image.ptr<uchar>(y) + x * image.channels();
      for (int c = 0; c < image.channels(); ++c) values[c].push_back(px[c]);
    }
  cv::Scalar m;
  for (int c = 0; c < image.channels() && !values[c].empty(); ++c) {
    auto mid = values[c].begin() + values[c].size() / 2;
    std::nth_element(values[c].begin(), mid, values[c].end());
    m[c] = *mid;
  }
  return m;
}

// Teeth at `q`: brighter than the lip tone by kTeethLumaMargin and than the face by
// kTeethOverFace, and (in a colour photo) nearly grey. Without the last two, the highlight on the
// lips of a closed mouth passed for teeth, on dark skin most of all (then the opened mouth kept the
// stretched lips).
bool looks_like_teeth(const cv::Mat& image, cv::Point2f q, const cv::Scalar& lip_tone,
                      double face) {
  const int x = std::clamp(int(std::lround(q.x)), 0, image.cols - 1);
  const int y = std::clamp(int(std::lround(q.y)), 0, image.rows - 1);
  const uchar* px = image.ptr<uchar>(y) + x * image.channels();
  cv::Scalar c;
  for (int k = 0; k < image.channels(); ++k) c[k] = px[k];
  const double l = luma(c, image.channels());
  if (l <= luma(lip_tone, image.channels()) + kTeethLumaMargin || l <= face + kTeethOverFace)
    return false;
  if (image.channels() < 3) return true;
  const double hi = std::max({c[0], c[1], c[2]}), lo = std::min({c[0], c[1], c[2]});
  return hi - lo <= kTeethMaxSaturation * hi;
}

// The lip tone: the median colour just inside the neutral outer lip contour, which is lip even
// when teeth show and the inner-lip points were placed together over them.
cv::Scalar lip_tone(const shape::Shape& neutral, const shape::Contour& outer,
                    const MouthRegion& m) {
  Eigen::RowVector2d centre(0, 0);
  for (int k : outer.points) centre += neutral.points().row(k);
  centre /= double(outer.points.size());
  cv::Mat spots(m.nbox.size(), CV_8U, cv::Scalar(0));
  for (int k : outer.points) {
    const Eigen::RowVector2d q =
        neutral.points().row(k) + kLipToneInset * (centre - neutral.points().row(k));
    cv::rectangle(spots,
                  cv::Rect(int(std::lround(q.x())) - 1 - m.nbox.x,
                           int(std::lround(q.y())) - 1 - m.nbox.y, 3, 3),
                  cv::Scalar(255), cv::FILLED);
  }
  return median_colour(m.neutral_mouth, spots);
}

// The neutral inner-lip polygon as a mask of the neutral mouth's box.
cv::Mat neutral_inside_mask(const MouthRegion& m) {
  cv::Mat inside(m.nbox.size(), CV_8U, cv::Scalar(0));
  cv::fillPoly(inside, fixed(m.neutral_poly, m.noff), cv::Scalar(255), cv::LINE_8, 4);
  return inside;
}

// The mean colour inside the neutral inner-lip polygon (0 where it covers no pixel).
cv::Scalar neutral_inside_colour(const MouthRegion& m) {
  return cv::mean(m.neutral_mouth, neutral_inside_mask(m));
}

// Whether a quarter or more of the neutral opening is lighter than the lips (teeth, a lit
// tongue), not a dark seam between parted lips (whose mean the teeth's gaps also darken).
bool lighter_quarter_inside(const MouthRegion& m, const cv::Scalar& tone) {
  const cv::Mat inside = neutral_inside_mask(m);
  const int channels = m.neutral_mouth.channels();
  std::vector<double> lumas;
  for (int y = 0; y < inside.rows; ++y)
    for (int x = 0; x < inside.cols; ++x) {
      if (!inside.at<uchar>(y, x)) continue;
      const uchar* px = m.neutral_mouth.ptr<uchar>(y) + x * channels;
      cv::Scalar c;
      for (int k = 0; k < channels; ++k) c[k] = px[k];
      lumas.push_back(luma(c, channels));
    }
  if (lumas.empty()) return false;
  const auto q = lumas.begin() + (3 * lumas.size()) / 4;
  std::nth_element(lumas.begin(), q, lumas.end());
  return *q > luma(tone, channels);
}

// Inner lips enclosing kOpenShareOfLips of the mouth are apart whatever is inside: a tongue has
// the lips' colour (a laughing HELEN face's mouth, 0.6 of its outer-lip area, passed for closed),
// and warm-lit yellowish teeth come close to it.
bool lips_apart(double neutral_area, const MouthRegion& m) {
  return neutral_area >= kOpenNeutralArea &&
         neutral_area >= kOpenShareOfLips * std::abs(cv::contourArea(m.neutral_lips));
}

// Open or closed: an inner-lip polygon of some area whose inside looks like the lips is a closed
// mouth with imprecise inner-lip points (the ASM places them apart on closed mouths too).
bool neutral_is_open(double neutral_area, const MouthRegion& m, const cv::Scalar& tone,
                     bool have_outer) {
  if (neutral_area < kOpenNeutralArea) return false;
  if (!have_outer || lips_apart(neutral_area, m)) return true;
  const cv::Scalar interior = neutral_inside_colour(m);
  double d2 = 0;
  for (int c = 0; c < m.neutral_mouth.channels(); ++c) d2 += std::pow(interior[c] - tone[c], 2);
  return d2 > kLipColourDistance * kLipColourDistance;
}

// Whether the neutral opening is on average lighter than the lips by kLightInsideMargin (teeth,
// a tongue), not a dark seam. (A beard darkens the lip tone, and its closed lips pass too: hence
// the teeth the caller asks for as well.)
bool light_inside(const MouthRegion& m, const cv::Scalar& tone) {
  const int channels = m.neutral_mouth.channels();
  return luma(neutral_inside_colour(m), channels) >= luma(tone, channels) + kLightInsideMargin;
}

// The share of the band where teeth show between the neutral lips that looks like teeth: the
// inner-lip polygon and kTeethBand of the mouth's height either side of its contour, inside the
// outer lips. The highlight in the middle of a lower lip lies outside the band. The decision is
// for the whole mouth: made per pixel it leaves holes.
double teeth_fraction(const MouthRegion& m, const cv::Scalar& tone, double face) {
  cv::Mat lips_area(m.nbox.size(), CV_8U, cv::Scalar(0)), band = lips_area.clone();
  cv::fillPoly(lips_area, fixed(m.neutral_lips, m.noff), cv::Scalar(255), cv::LINE_8, 4);
  const auto inner = fixed(m.neutral_poly, m.noff);
  cv::fillPoly(band, inner, cv::Scalar(255), cv::LINE_8, 4);
  const double height = cv::boundingRect(m.neutral_lips).height;
  const int thickness = std::max(1, int(std::lround(2 * kTeethBand * height)));
  cv::polylines(band, inner, true, cv::Scalar(255), thickness, cv::LINE_8, 4);
  band &= lips_area;
  int area = 0, teeth = 0;
  for (int y = 0; y < m.nbox.height; ++y)
    for (int x = 0; x < m.nbox.width; ++x) {
      if (!band.at<uchar>(y, x)) continue;
      ++area;
      if (looks_like_teeth(m.neutral_mouth, cv::Point2f(float(x), float(y)), tone, face)) ++teeth;
    }
  return area > 0 ? double(teeth) / area : 0.0;
}

}  // namespace

double luma(const cv::Scalar& c, int channels) {
  return channels == 3 ? 0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2] : c[0];
}

// The luma of a colour made for a photo of `channels` (a grey photo takes the channels' mean).
double luma3(const cv::Vec3d& v, int channels) {
  return channels >= 3 ? 0.114 * v[0] + 0.587 * v[1] + 0.299 * v[2] : (v[0] + v[1] + v[2]) / 3;
}

bool find_region(const cv::Mat& warped, const cv::Mat& photo, const shape::Shape& neutral,
                 const shape::Shape& expressed, const shape::Contour* outer, MouthRegion& m) {
  m.lips = outer ? polygon(expressed, *outer) : m.open_poly;
  cv::Rect box = cv::boundingRect(m.lips);
  const int pad = std::max(4, box.width / 8);
  m.box = cv::Rect(box.x - pad, box.y - pad, box.width + 2 * pad, box.height + 2 * pad) &
          cv::Rect(0, 0, warped.cols, warped.rows);
  if (m.box.area() == 0) return false;
  m.offset = cv::Point2f(float(m.box.x), float(m.box.y));
  m.opening = cv::Mat(m.box.size(), CV_8U, cv::Scalar(0));
  cv::fillPoly(m.opening, fixed(m.open_poly, m.offset), cv::Scalar(255), cv::LINE_8, 4);
  m.neutral_lips = outer ? polygon(neutral, *outer) : m.neutral_poly;
  const cv::Rect nb = cv::boundingRect(m.neutral_lips);
  m.nbox = cv::Rect(nb.x - 2, nb.y - 2, nb.width + 4, nb.height + 4) &
           cv::Rect(0, 0, photo.cols, photo.rows);
  if (m.nbox.area() == 0) return false;
  m.noff = cv::Point2f(float(m.nbox.x), float(m.nbox.y));
  m.neutral_mouth = photo(m.nbox);
  return true;
}

NeutralMouth read_neutral_mouth(const MouthRegion& m, const cv::Mat& photo,
                                const shape::Shape& neutral, const shape::Contour* outer,
                                double neutral_area) {
  NeutralMouth n;
  if (outer) n.tone = lip_tone(neutral, *outer, m);
  n.open = neutral_is_open(neutral_area, m, n.tone, outer != nullptr);
  if (outer) n.teeth_fraction = teeth_fraction(m, n.tone, face_luma(photo, neutral));
  n.shows_teeth = n.teeth_fraction >= kTeethFraction;
  n.some_teeth_light = n.teeth_fraction >= kSomeTeeth && light_inside(m, n.tone);
  n.apart_light = outer && lips_apart(neutral_area, m) && lighter_quarter_inside(m, n.tone);
  return n;
}

}  // namespace mien::fap::detail
