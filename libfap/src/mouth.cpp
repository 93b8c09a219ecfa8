// The opened mouth: which pixels of the expression's opening to shade, and how (mouth.hpp).
#include "mien/fap/mouth.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "lip_contours.hpp"
#include "mien/fap/texture.hpp"
#include "mien/fap/warp.hpp"

namespace mien::fap {
namespace {

using detail::contour_named;
using detail::fixed;
using detail::polygon;

// Openings smaller than this (px^2), or not larger than the neutral's, are left as warped.
constexpr double kMinOpeningArea = 4.0;
// So are openings whose mean height (area / the inner-lip corners' distance) is under this (px):
// the seam between meeting lips is in the warped texture already, and shading a sub-pixel band
// drew a hard stepped black line between them.
constexpr double kMinOpeningHeight = 1.5;
// Interior colour of an open neutral mouth is used above this area (px^2).
constexpr double kOpenNeutralArea = 30.0;
// A neutral mouth open (its inside not lip-coloured) over at least this share of the
// expression's opening keeps its own interior (part_own_teeth), even where one was learned.
constexpr double kOwnInteriorShare = 0.5;
// Such a mouth opened by at most 1 / kStretchShare is left as warped (its interior stretched).
constexpr double kStretchShare = 0.75;
// An opening lighter than the lips by this (luma, 8-bit) where the teeth test finds some teeth
// (this share of its band, short of kTeethFraction) shows teeth.
constexpr double kLightInsideMargin = 20.0;
constexpr double kSomeTeeth = 0.02;
// Inner lips enclosing at least this share of the outer lips' area are apart. On the HELEN
// validation split's closed mouths (true inner lips meeting) the shipped ASM's inner lips enclose
// a median 0.07 of it, 0.21 at the 90th percentile; 41 of the 45 faces it fits at 0.3 or more are
// open (at 0.4, 17 of 19, and most open smiles fall below: 2026-12-22).
constexpr double kOpenShareOfLips = 0.3;
// The lip tone is sampled this fraction of the way from the outer lip points to the mouth's
// centre (3x3 px each): lip even when teeth show.
constexpr double kLipToneInset = 0.15;
// A cavity darkens from kCavityShadeAtLips of the lip tone at the lips by kCavityShadeDrop in its
// middle; an open mouth's own colour darkens by kOpenShadeDrop towards the middle.
constexpr double kCavityShadeAtLips = 0.30;
constexpr double kCavityShadeDrop = 0.14;
constexpr double kOpenShadeDrop = 0.25;
// The feathered edge: a Gaussian of max(kFeatherMinSigma, kFeatherSigmaPerDepth * the opening's
// depth) px, then gained by kFeatherGain and clipped at 1.
constexpr double kFeatherMinSigma = 0.7;
constexpr double kFeatherSigmaPerDepth = 0.12;
constexpr double kFeatherGain = 1.5;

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

double luma(const cv::Scalar& c, int channels) {
  return channels == 3 ? 0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2] : c[0];
}

// The luma of a colour made for a photo of `channels` (a grey photo takes the channels' mean).
double luma3(const cv::Vec3d& v, int channels) {
  return channels >= 3 ? 0.114 * v[0] + 0.587 * v[1] + 0.299 * v[2] : (v[0] + v[1] + v[2]) / 3;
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

bool inside_triangle(const cv::Point2d& p, const cv::Point2d& a, const cv::Point2d& b,
                     const cv::Point2d& c) {
  const double d1 = signed_area2(p, a, b), d2 = signed_area2(p, b, c), d3 = signed_area2(p, c, a);
  const bool neg = d1 < 0 || d2 < 0 || d3<0, pos = d1> 0 || d2 > 0 || d3 > 0;
  return !(neg && pos);
}

// Where the work happens: the expression's opening in a box around its lips, and the neutral
// mouth in the box of its lips (masks stay box-sized, not photo-sized).
struct MouthRegion {
  std::vector<cv::Point2f> open_poly, neutral_poly, lips, neutral_lips;
  cv::Rect box, nbox;
  cv::Point2f offset, noff;
  cv::Mat opening;        // box-sized: the expression's inner-lip polygon
  cv::Mat neutral_mouth;  // the photo in nbox
};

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

// The mean colour inside the neutral inner-lip polygon (0 where it covers no pixel).
cv::Scalar neutral_inside_colour(const MouthRegion& m) {
  cv::Mat inside(m.nbox.size(), CV_8U, cv::Scalar(0));
  cv::fillPoly(inside, fixed(m.neutral_poly, m.noff), cv::Scalar(255), cv::LINE_8, 4);
  return cv::mean(m.neutral_mouth, inside);
}

// Whether a quarter or more of the neutral opening is lighter than the lips (teeth, a lit
// tongue), not a dark seam between parted lips (whose mean the teeth's gaps also darken).
bool lighter_quarter_inside(const MouthRegion& m, const cv::Scalar& tone) {
  cv::Mat inside(m.nbox.size(), CV_8U, cv::Scalar(0));
  cv::fillPoly(inside, fixed(m.neutral_poly, m.noff), cv::Scalar(255), cv::LINE_8, 4);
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

// Which pixels of the opening took their texture from outside the neutral opening (those are the
// stretched lip band): 255 in the returned box-sized mask.
cv::Mat stretched_pixels(const Mesh& mesh, const shape::Shape& expressed, const MouthRegion& m,
                         bool neutral_open) {
  const auto to = moved_vertices(mesh, expressed);
  const auto affines = triangle_affines(mesh, mesh.vertices, to);
  const cv::Rect& box = m.box;
  std::vector<int> near;  // triangles overlapping the box
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (int v : mesh.triangles[t]) {
      x0 = std::min(x0, to[v].x), x1 = std::max(x1, to[v].x);
      y0 = std::min(y0, to[v].y), y1 = std::max(y1, to[v].y);
    }
    if (x1 >= box.x && x0 <= box.x + box.width && y1 >= box.y && y0 <= box.y + box.height)
      near.push_back(int(t));
  }
  cv::Mat stretched(box.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < box.height; ++y) {
    const uchar* o = m.opening.ptr<uchar>(y);
    uchar* s = stretched.ptr<uchar>(y);
    for (int x = 0; x < box.width; ++x) {
      if (!o[x]) continue;
      const cv::Point2d p(x + box.x, y + box.y);
      for (int t : near) {
        const auto& tri = mesh.triangles[t];
        if (!inside_triangle(p, to[tri[0]], to[tri[1]], to[tri[2]])) continue;
        const cv::Matx23d& a = affines[t];
        const cv::Point2f q(float(a(0, 0) * p.x + a(0, 1) * p.y + a(0, 2)),
                            float(a(1, 0) * p.x + a(1, 1) * p.y + a(1, 2)));
        const bool from_opening =
            neutral_open && cv::pointPolygonTest(m.neutral_poly, q, true) >= 0.5;
        if (!from_opening) s[x] = 255;
        break;
      }
    }
  }
  return stretched;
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

// The fill tone: the neutral opening's own colour, or (a cavity) the warped lips' colour.
cv::Scalar fill_tone(bool cavity, const MouthRegion& m, const cv::Mat& photo,
                     const cv::Mat& warped) {
  if (!cavity) {
    cv::Mat inside(m.box.size(), CV_8U, cv::Scalar(0));
    cv::fillPoly(inside, fixed(m.neutral_poly, m.offset), cv::Scalar(255), cv::LINE_8, 4);
    return cv::mean(photo(m.box), inside);
  }
  cv::Mat lip_mask(m.box.size(), CV_8U, cv::Scalar(0));
  cv::fillPoly(lip_mask, fixed(m.lips, m.offset), cv::Scalar(255), cv::LINE_8, 4);
  lip_mask.setTo(0, m.opening);
  return cv::countNonZero(lip_mask) > 0 ? cv::mean(warped(m.box), lip_mask)
                                        : cv::mean(warped(m.box), m.opening);
}

// A learned interior (texture_apply.hpp) in the mouth's box, the face luma it is scaled by, and
// how it is coloured on this face.
struct Interior {
  FrameWarp colour;  // colour / the reference (interior_reference_colour); empty when none learned
  cv::Vec3d reference{0, 0, 0};  // this face's reference, per channel (B, G, R)
  double luma = 0;               // the reference's luma
  // Learned from grey photos (Yale's) and put on a colour face: its dark parts take the lips'
  // chromaticity, as the tongue, gums and the cavity's shade are red, while parts as light as the
  // eye whites (teeth) stay grey; and it is made no darker than the shaded cavity (the floor:
  // 0.30 of the lip luma at the lips to 0.16 in the middle): grey photos lit from above have an
  // almost black cavity (luma 7 of 255 on the demo face), which on a face lit from the front
  // reads as a hole cut in it.
  bool tint = false;
  cv::Vec3d lip_chroma{1, 1, 1};  // the lip tone / its luma, per channel
  double lip_luma = 0;            // the floor's scale (0: no floor)
};

// Whether every pixel of `interior` (CV_32FC3) has equal channels: learned from grey photos.
bool grey_interior(const cv::Mat& interior) {
  for (int y = 0; y < interior.rows; ++y)
    for (int x = 0; x < interior.cols; ++x) {
      const cv::Vec3f& v = interior.at<cv::Vec3f>(y, x);
      if (std::abs(v[0] - v[1]) > 1e-4f || std::abs(v[1] - v[2]) > 1e-4f) return false;
    }
  return true;
}

Interior learned_interior(const Mesh& mesh, const shape::Shape& expressed,
                          const TextureRequest& texture, const cv::Mat& photo,
                          const shape::Scheme& scheme, const shape::Shape& neutral,
                          const cv::Scalar& tone, const MouthRegion& m) {
  Interior in;
  in.colour = interior_in_photo(mesh, expressed, texture, m.box);
  const cv::Scalar ref =
      interior_reference_colour(texture.interior_reference, photo, scheme, neutral);
  const int channels = photo.channels();
  in.reference = cv::Vec3d(ref[0], ref[1], ref[2]);
  if (channels < 3) in.reference = cv::Vec3d(ref[0], ref[0], ref[0]);
  in.luma = luma3(in.reference, channels);
  const double lip = luma(tone, channels);
  // A grey photo read as colour has equal channels: its lip tone too.
  const bool colour_face =
      channels >= 3 &&
      std::max({tone[0], tone[1], tone[2]}) - std::min({tone[0], tone[1], tone[2]}) > 2.0;
  if (colour_face && lip > 1.0 && grey_interior(texture.texture->interior)) {
    in.tint = true;
    in.lip_luma = lip;
    for (int c = 0; c < 3; ++c) in.lip_chroma[c] = tone[c] / lip;
  }
  return in;
}

// The learned interior's colour at one pixel `depth` (0 at the lips, 1 in the middle) into the
// opening, on this face: its relative colour times the face's reference, channel by channel,
// lifted to the floor (its chromaticity kept) and, when it came from grey photos, its dark parts
// given the lips' chromaticity.
cv::Vec3d interior_colour(const Interior& in, const cv::Vec3f& rel, int channels, double depth) {
  const cv::Vec3d v(rel[0] * in.reference[0], rel[1] * in.reference[1], rel[2] * in.reference[2]);
  const double y = luma3(v, channels);
  // A smooth floor: sqrt(y^2 + floor^2) is y where y is well above the floor.
  const double floor = in.lip_luma * (kCavityShadeAtLips - kCavityShadeDrop * depth);
  const double lifted = std::sqrt(y * y + floor * floor);
  // The colour per unit of luma: the pixel's, or where it is black the reference's.
  cv::Vec3d chroma = y > 1e-6 ? v / y : in.reference / std::max(1e-6, in.luma);
  if (in.tint) {
    const double w = std::clamp(1.0 - lifted / std::max(1.0, in.luma), 0.0, 1.0);
    chroma = (1.0 - w) * chroma + w * in.lip_chroma;
  }
  return chroma * lifted;
}

// Shades the stretched pixels with the learned interior where there is one, else with `tone`,
// darker with depth into the opening; feathered.
void shade(cv::Mat& warped, const MouthRegion& m, const cv::Mat& stretched, const cv::Scalar& tone,
           bool cavity, const Interior& interior) {
  cv::Mat dist;  // depth inside the opening: 0 at the lips
  cv::distanceTransform(m.opening, dist, cv::DIST_L2, 3);
  double max_dist = 0;
  cv::minMaxLoc(dist, nullptr, &max_dist);
  cv::Mat alpha;
  stretched.convertTo(alpha, CV_32F, 1.0 / 255);
  cv::GaussianBlur(alpha, alpha, cv::Size(),
                   std::max(kFeatherMinSigma, kFeatherSigmaPerDepth * max_dist));
  alpha = cv::min(alpha * kFeatherGain, 1.0);
  const int channels = warped.channels();
  for (int y = 0; y < m.box.height; ++y) {
    uchar* px = warped.ptr<uchar>(y + m.box.y) + m.box.x * channels;
    const float* a = alpha.ptr<float>(y);
    const float* d = dist.ptr<float>(y);
    for (int x = 0; x < m.box.width; ++x) {
      if (a[x] <= 0.f) continue;
      const double depth = max_dist > 0 ? std::min(1.0, d[x] / max_dist) : 1.0;
      if (!interior.colour.image.empty() && interior.colour.covered.at<uchar>(y, x)) {
        const cv::Vec3d learned =
            interior_colour(interior, interior.colour.image.at<cv::Vec3f>(y, x), channels, depth);
        for (int c = 0; c < channels; ++c) {
          uchar& v = px[x * channels + c];
          const double value =
              channels >= 3 ? learned[c] : (learned[0] + learned[1] + learned[2]) / 3;
          v = cv::saturate_cast<uchar>((1 - a[x]) * v + a[x] * value);
        }
        continue;
      }
      const double s =
          cavity ? kCavityShadeAtLips - kCavityShadeDrop * depth : 1.0 - kOpenShadeDrop * depth;
      for (int c = 0; c < channels; ++c) {
        uchar& v = px[x * channels + c];
        v = cv::saturate_cast<uchar>((1 - a[x]) * v + a[x] * tone[c] * s);
      }
    }
  }
}

// Bilinear sample of an 8-bit image at q (clamped to the image).
cv::Vec3d sample(const cv::Mat& image, double qx, double qy) {
  qx = std::clamp(qx, 0.0, image.cols - 1.0);
  qy = std::clamp(qy, 0.0, image.rows - 1.0);
  const int x0 = std::min(int(qx), std::max(0, image.cols - 2));
  const int y0 = std::min(int(qy), std::max(0, image.rows - 2));
  const int x1 = std::min(x0 + 1, image.cols - 1), y1 = std::min(y0 + 1, image.rows - 1);
  const double fx = qx - x0, fy = qy - y0;
  const int n = image.channels();
  cv::Vec3d v;
  for (int c = 0; c < n && c < 3; ++c) {
    const auto at = [&](int y, int x) { return double(image.ptr<uchar>(y)[x * n + c]); };
    v[c] = (1 - fy) * ((1 - fx) * at(y0, x0) + fx * at(y0, x1)) +
           fy * ((1 - fx) * at(y1, x0) + fx * at(y1, x1));
  }
  return v;
}

// The inner lips of `s` in a frame whose u runs from the mouth's left corner to its right (the
// corners chosen on the neutral shape, so that both shapes' frames match), v down the face.
struct LipFrame {
  detail::ContourFrame f;
  std::vector<Eigen::Vector2d> upper, lower;  // the lips' (u, v) profiles (ContourFrame::profile)
  double length = 0;
};

LipFrame lip_frame(const shape::Shape& s, const std::vector<int>& idx, int a, int b,
                   bool first_is_upper) {
  LipFrame l;
  l.f = detail::contour_frame(s, idx, a, b);
  l.upper = l.f.profile(first_is_upper ? l.f.chain1 : l.f.chain2);
  l.lower = l.f.profile(first_is_upper ? l.f.chain2 : l.f.chain1);
  l.length = (s.points().row(idx[b]) - s.points().row(idx[a])).norm();
  return l;
}

// A neutral mouth that shows its teeth, opened wider by the expression, keeps them as they are:
// the neutral opening goes with the upper lip at its own height (stretched only along the mouth,
// as it widens), as the upper teeth stay with the skull when the jaw drops, and where the
// expression opens wider than the neutral, the rest down to the lower lip is the dark cavity.
// Returns the pixels changed. Filling such a mouth with the learned interior replaced the person's
// own teeth (the astronaut's surprise: a flat dark opening with a hard edge; her smile: the learned
// teeth squeezed into a mottled band), and the plain warp stretched them to the new height.
int part_own_teeth(cv::Mat& warped, const cv::Mat& photo, const shape::Shape& neutral,
                   const shape::Shape& expressed, const shape::Contour& inner,
                   const shape::Contour* outer, const cv::Scalar& tone, const MouthRegion& m) {
  const auto& idx = inner.points;
  auto [a, b] = detail::farthest_pair(neutral, idx);
  if (neutral.x(idx[a]) > neutral.x(idx[b])) std::swap(a, b);
  const detail::ContourFrame probe = detail::contour_frame(neutral, idx, a, b);
  if (probe.chain1.empty() || probe.chain2.empty()) return 0;
  const bool first_is_upper = detail::first_chain_is_upper(probe, neutral, outer);
  const LipFrame n = lip_frame(neutral, idx, a, b, first_is_upper);
  const LipFrame e = lip_frame(expressed, idx, a, b, first_is_upper);
  if (n.length <= 0 || e.length <= 0) return 0;
  const auto v_at = &detail::ContourFrame::v_at;
  const int channels = warped.channels();
  // The cavity's weight and its premultiplied colour, feathered before they are laid on.
  cv::Mat alpha(m.box.size(), CV_32F, cv::Scalar(0)), dark(m.box.size(), CV_32FC3, cv::Scalar(0));
  int changed = 0;
  double deepest = 0;  // the cavity's largest height, px
  for (int y = 0; y < m.box.height; ++y) {
    const uchar* open = m.opening.ptr<uchar>(y);
    uchar* px = warped.ptr<uchar>(y + m.box.y) + m.box.x * channels;
    for (int x = 0; x < m.box.width; ++x) {
      if (!open[x]) continue;
      const Eigen::RowVector2d d = Eigen::RowVector2d(x + m.box.x, y + m.box.y) - e.f.o;
      const double u = d.dot(e.f.u), v = d.dot(e.f.v);
      const double up_e = v_at(e.upper, u), low_e = v_at(e.lower, u);
      const double un = std::clamp(u / e.length, 0.0, 1.0) * n.length;
      const double up_n = v_at(n.upper, un), low_n = v_at(n.lower, un);
      const double h_n = std::max(0.0, low_n - up_n), extra = (low_e - up_e) - h_n;
      if (extra < kMinOpeningHeight) continue;  // hardly wider here: the warp is right
      deepest = std::max(deepest, extra);
      // The neutral opening at its own height under the upper lip, then the cavity down to the
      // lower lip, reached over 1.5 px below the teeth.
      const double below = v - up_e;
      const double vn = up_n + std::clamp(below, 0.0, std::max(0.0, h_n - 0.5));
      const Eigen::RowVector2d q = n.f.o + un * n.f.u + vn * n.f.v;
      const cv::Vec3d teeth = sample(photo, q.x(), q.y());
      for (int c = 0; c < channels; ++c)
        px[x * channels + c] = cv::saturate_cast<uchar>(teeth[std::min(c, 2)]);
      const double into = below - h_n;
      const float w = float(std::clamp(into / 1.5, 0.0, 1.0));
      const double middle = std::clamp(1.0 - std::abs(2.0 * into / extra - 1.0), 0.0, 1.0);
      const double shade = kCavityShadeAtLips - kCavityShadeDrop * middle;
      alpha.at<float>(y, x) = w;
      for (int c = 0; c < 3; ++c) dark.at<cv::Vec3f>(y, x)[c] = float(w * tone[c] * shade);
      ++changed;
    }
  }
  // Feathered as shade() feathers a filled opening, by its depth (half the cavity's height): at
  // 0.7 px everywhere a large cavity's edge on the lower lip was a cut-out's.
  const double sigma = std::max(kFeatherMinSigma, kFeatherSigmaPerDepth * deepest / 2);
  cv::GaussianBlur(alpha, alpha, cv::Size(), sigma);
  cv::GaussianBlur(dark, dark, cv::Size(), sigma);
  for (int y = 0; y < m.box.height; ++y) {
    uchar* px = warped.ptr<uchar>(y + m.box.y) + m.box.x * channels;
    for (int x = 0; x < m.box.width; ++x) {
      const float a = alpha.at<float>(y, x);
      if (a <= 1e-3f) continue;
      const cv::Vec3f colour = dark.at<cv::Vec3f>(y, x) / a;
      const float weight = std::min(1.0f, a * float(kFeatherGain));
      for (int c = 0; c < channels; ++c) {
        uchar& value = px[x * channels + c];
        value = cv::saturate_cast<uchar>((1 - weight) * value + weight * colour[std::min(c, 2)]);
      }
    }
  }
  return changed;
}

}  // namespace

MouthFill fill_open_mouth(cv::Mat& warped, const cv::Mat& photo, const Mesh& mesh,
                          const shape::Scheme& scheme, const shape::Shape& neutral,
                          const shape::Shape& expressed, const TextureRequest* texture) {
  MouthFill r;
  const shape::Contour* inner = contour_named(scheme, "inner_lips");
  const shape::Contour* outer = contour_named(scheme, "outer_lips");
  if (!inner || warped.empty()) return r;
  MouthRegion m;
  m.open_poly = polygon(expressed, *inner);
  m.neutral_poly = polygon(neutral, *inner);
  r.neutral_area = std::abs(cv::contourArea(m.neutral_poly));
  r.expression_area = std::abs(cv::contourArea(m.open_poly));
  if (r.expression_area < kMinOpeningArea || r.expression_area <= r.neutral_area) return r;
  if (!find_region(warped, photo, neutral, expressed, outer, m)) return r;
  const cv::Scalar tone = outer ? lip_tone(neutral, *outer, m) : cv::Scalar();
  const bool inside_is_lip = !neutral_is_open(r.neutral_area, m, tone, outer != nullptr);
  if (outer) r.teeth_fraction = teeth_fraction(m, tone, face_luma(photo, neutral));
  const bool shows_teeth = r.teeth_fraction >= kTeethFraction;
  // The person's own teeth (and tongue) stay, parted by the cavity where the expression opens
  // wider, whether or not an interior was learned, where the neutral
  // - shows teeth between inner lips placed apart;
  // - has inner lips apart by kOpenShareOfLips of the mouth with a quarter of the inside lighter
  //   than the lips (the teeth test misses yellow, warm-lit teeth: the learned surprise's cavity
  //   was laid over such a smile's upper teeth, and a sad face's slit cut across them);
  // - is open over half the expression's opening;
  // - or is open, lighter inside than its lips and shows some teeth (teeth the test mostly
  //   misses: yellow, warm-lit, on very light skin).
  // The learned interior painted a grey crescent across a laughing HELEN face's tongue under its
  // own teeth, and laid a dark opening over other smiles' upper teeth. A dark seam between
  // slightly parted lips still takes the learned interior.
  r.own_interior = !shows_teeth && !inside_is_lip &&
                   ((outer && lips_apart(r.neutral_area, m) && lighter_quarter_inside(m, tone)) ||
                    r.neutral_area >= kOwnInteriorShare * r.expression_area ||
                    (r.teeth_fraction >= kSomeTeeth && light_inside(m, tone)));
  if ((shows_teeth || r.own_interior) && r.neutral_area >= kOpenNeutralArea) {
    r.opening_area = r.expression_area - r.neutral_area;
    // Opened a little more (up to a third): the warp's stretch of the person's own interior is the
    // better picture. Parted, the same laughing face's tongue floated over a dark V along the
    // lower lip, where a dropping jaw would open the gap under the upper teeth.
    if (r.own_interior && r.neutral_area >= kStretchShare * r.expression_area) return r;
    r.shaded_pixels = part_own_teeth(warped, photo, neutral, expressed, *inner, outer, tone, m);
    r.applied = r.shaded_pixels > 0;
    r.own_teeth = r.applied && shows_teeth;
    r.own_interior = r.own_interior && r.applied;
    return r;
  }
  // Inner-lip points placed apart on a closed mouth (the ASM does) enclose lip, not an opening:
  // only the expression's growth of the polygon opens the mouth, in the middle between the lips.
  // Taking the whole polygon made an expression that barely moves the lips (sad) cut a dark slit
  // between them. The opening is the polygon narrowed to that growth.
  shape::Shape opened = expressed;
  if (inside_is_lip && r.neutral_area > 0) {
    const double growth = r.expression_area - r.neutral_area;
    if (growth < kMinOpeningArea) return r;
    opened = narrow_inner_lips(scheme, expressed, growth / r.expression_area);
    m.open_poly = polygon(opened, *inner);
    m.opening.setTo(0);
    cv::fillPoly(m.opening, fixed(m.open_poly, m.offset), cv::Scalar(255), cv::LINE_8, 4);
  }
  r.opening_area = std::abs(cv::contourArea(m.open_poly));
  const auto [a, b] = detail::farthest_pair(opened, inner->points);
  const double width =
      (opened.points().row(inner->points[a]) - opened.points().row(inner->points[b])).norm();
  if (width <= 0 || r.opening_area < kMinOpeningHeight * width) return r;
  // A neutral mouth that shows teeth although its inner-lip points were placed together (the
  // ASM does that on smiling photos) is open: without a learned interior its warped texture,
  // teeth, is the better picture. With one the opening is filled: the test cannot tell teeth from
  // the light lower lip of some closed mouths (dark skin, a beard), and learned teeth stretched to
  // the new opening look better than the neutral's teeth stretched. What lies between slightly
  // parted neutral lips is a dark seam, not an interior to stretch.
  const bool learned = texture && texture->interior;
  if (!learned && shows_teeth) return r;
  const bool neutral_open = !learned && !inside_is_lip;
  r.cavity = !neutral_open;
  const cv::Mat stretched = stretched_pixels(mesh, expressed, m, neutral_open);
  r.shaded_pixels = cv::countNonZero(stretched);
  if (r.shaded_pixels == 0) return r;
  Interior interior;
  if (learned) {
    interior = learned_interior(mesh, opened, *texture, photo, scheme, neutral, tone, m);
    r.learned = true;
  }
  shade(warped, m, stretched, fill_tone(r.cavity, m, photo, warped), r.cavity, interior);
  r.applied = true;
  return r;
}

}  // namespace mien::fap
