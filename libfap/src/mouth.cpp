// The opened mouth: which pixels of the expression's opening to shade, and how (mouth.hpp).
#include "mien/fap/mouth.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "lip_contours.hpp"
#include "mien/fap/texture.hpp"
#include "mien/fap/warp.hpp"
#include "neutral_mouth.hpp"
#include "own_teeth.hpp"

namespace mien::fap {
namespace {

using detail::contour_named;
using detail::find_region;
using detail::fixed;
using detail::kFeatherGain;
using detail::kFeatherMinSigma;
using detail::kFeatherSigmaPerDepth;
using detail::kMinOpeningHeight;
using detail::kOpenNeutralArea;
using detail::luma;
using detail::luma3;
using detail::MouthRegion;
using detail::polygon;

// Openings smaller than this (px^2), or not larger than the neutral's, are left as warped.
constexpr double kMinOpeningArea = 4.0;
// A neutral mouth open (its inside not lip-coloured) over at least this share of the
// expression's opening keeps its own interior (part_own_teeth), even where one was learned.
constexpr double kOwnInteriorShare = 0.5;
// Such a mouth opened by at most 1 / kStretchShare is left as warped (its interior stretched).
constexpr double kStretchShare = 0.75;
// A cavity darkens from kCavityShadeAtLips of the lip tone at the lips by kCavityShadeDrop in its
// middle; an open mouth's own colour darkens by kOpenShadeDrop towards the middle.
constexpr double kCavityShadeAtLips = 0.30;
constexpr double kCavityShadeDrop = 0.14;
constexpr double kOpenShadeDrop = 0.25;
// Lips at least this saturated (max - min channel over luma) keep a learned colour interior's
// colour in full: the 10th percentile of London's 70 neutral faces (median 0.43; 8 of the 87
// HELEN test photos are grey, 0, and a few faded, 0.02-0.09), measured 2026-12-22.
constexpr double kColourfulLips = 0.32;

bool inside_triangle(const cv::Point2d& p, const cv::Point2d& a, const cv::Point2d& b,
                     const cv::Point2d& c) {
  const double d1 = signed_area2(p, a, b), d2 = signed_area2(p, b, c), d3 = signed_area2(p, c, a);
  const bool neg = d1 < 0 || d2 < 0 || d3<0, pos = d1> 0 || d2 > 0 || d3 > 0;
  return !(neg && pos);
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
  // Learned from colour photos and put on a grey or faded one: the share of its own colour (its
  // chroma off the reference's) it keeps, the face's lip saturation over kColourfulLips. Red gums
  // and yellow teeth in a black-and-white photo read as painted in.
  double saturation = 1.0;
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
  // The lip tone's spread over its channels: a grey photo read as colour has equal channels.
  const double spread =
      channels >= 3 ? std::max({tone[0], tone[1], tone[2]}) - std::min({tone[0], tone[1], tone[2]})
                    : 0.0;
  const bool colour_face = spread > 2.0;
  const bool grey = grey_interior(texture.texture->interior);
  if (colour_face && lip > 1.0 && grey) {
    in.tint = true;
    in.lip_luma = lip;
    for (int c = 0; c < 3; ++c) in.lip_chroma[c] = tone[c] / lip;
  }
  if (!grey && channels >= 3)
    in.saturation = std::clamp(spread / std::max(1.0, lip) / kColourfulLips, 0.0, 1.0);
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
  const cv::Vec3d plain = in.reference / std::max(1e-6, in.luma);  // the reference's chroma
  cv::Vec3d chroma = y > 1e-6 ? v / y : plain;
  chroma = plain + in.saturation * (chroma - plain);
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
  const detail::NeutralMouth seen =
      detail::read_neutral_mouth(m, photo, neutral, outer, r.neutral_area);
  const cv::Scalar& tone = seen.tone;
  const bool inside_is_lip = !seen.open;
  r.teeth_fraction = seen.teeth_fraction;
  const bool shows_teeth = seen.shows_teeth;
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
                   (seen.apart_light || r.neutral_area >= kOwnInteriorShare * r.expression_area ||
                    seen.some_teeth_light);
  if ((shows_teeth || r.own_interior) && r.neutral_area >= kOpenNeutralArea) {
    r.opening_area = r.expression_area - r.neutral_area;
    // Opened a little more (up to a third): the warp's stretch of the person's own interior is the
    // better picture. Parted, the same laughing face's tongue floated over a dark V along the
    // lower lip, where a dropping jaw would open the gap under the upper teeth.
    if (r.own_interior && r.neutral_area >= kStretchShare * r.expression_area) return r;
    r.shaded_pixels =
        detail::part_own_teeth(warped, photo, neutral, expressed, *inner, outer, tone, m);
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
