// Expression textures: what an expression changes in the skin and the mouth beyond where the
// landmarks go, learned per expression from the same labelled set as the FAP table, in a canonical
// frame (the table's mean neutral shape moved by the expression, at a fixed scale):
// - the expression ratio image (Liu, Shan, Zhang 2001, "Expressive expression mapping with ratio
//   images"): the mean over subjects of log(expression / neutral) luma, both photos warped onto the
//   canonical expression shape, so that smile lines, cheek shading and brow creases remain while
//   the geometry cancels; applied multiplicatively after the warp;
// - the mouth interior (teeth, dark cavity): the colour inside the inner lips of the subjects whose
//   mouth is open, relative to each subject's eye-white luma so that it can be matched to a new
//   face's tone and lighting, as one subject's (the medoid: real teeth) or their mean.
// Learning is in texture_learn.hpp, applying in texture_apply.hpp.
// Thread-safety: plain data.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mien/core/enum_names.hpp"
#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::fap {

// Which of the learned textures a synthesis applies.
enum class TextureMode {
  kAll,    // the ratio image and the mouth interior
  kRatio,  // the ratio image only (an opened mouth is shaded as a cavity)
  kMouth,  // the mouth interior only
  kNone,   // neither, and no mouth shading: the paper's geometry-only method
};
inline constexpr EnumNames<TextureMode, 4> kTextureModeNames{{{TextureMode::kAll, "all"},
                                                              {TextureMode::kRatio, "ratio"},
                                                              {TextureMode::kMouth, "mouth"},
                                                              {TextureMode::kNone, "none"}}};
MIEN_ENUM_FUNCTIONS(TextureMode, kTextureModeNames, texture_mode_from_string, "texture mode")

// Texture pixel (u, v) shows the table frame's point (x0 + u / scale, y0 + v / scale).
struct TextureFrame {
  double x0 = 0, y0 = 0;
  double scale = 1.0;  // texture pixels per frame unit (the frame has its eye corners 100 apart)
  cv::Size size;
  std::vector<cv::Point2d> to_pixels(const shape::Shape& frame_shape) const;
};

struct ExpressionTexture {
  std::string name;
  int n_pairs = 0;  // (neutral, expression) photo pairs averaged into the ratio image
  int n_open = 0;   // of them with the mouth open: the interior is learned from these
  // frame.size, CV_32F: the mean log luma ratio, smoothed, 0 (no change) outside the face and
  // inside the inner lips.
  cv::Mat log_ratio;
  // The interior in the box of the canonical inner lips: CV_32FC3 colour / the subject's
  // reference (interior_reference_colour); empty when no pair has an open mouth.
  cv::Rect interior_box;
  cv::Mat interior;
};

// What a mouth interior is measured against (the tables' key textures.interior_reference; tables
// written before 2026-12-15 have none and are read as kFace, relative to face_luma): the face's
// mean luma, the eye whites' luma (tables of 2026-12-15 to 2026-12-18), or since 2026-12-19 the
// eye whites' colour, channel by channel, so that the teeth take the light's colour on the new
// face as the eye whites do (white teeth from a studio set looked blue-grey on a face lit orange).
enum class InteriorReference { kFace, kEyeWhites, kEyeWhiteColour };

// How the log ratio is held within [-max_darken, max_brighten] (the tables' key
// textures.ratio_bound; tables written before 2026-12-19 have none and are read as kHard).
// kHard clamps; kSoft leaves a value within half a bound b as it is and bends one beyond towards
// the bound: b - b^2 / (4 |v|), which meets the line with the same slope and nears b without
// reaching it. Clamped, a mean ratio beyond its bound was a flat plateau whose rim showed on a
// new face as a blotch with an edge (the sad chin and jaw learned from Yale, at mu 2 and 3).
enum class RatioBound { kHard, kSoft };
inline constexpr EnumNames<RatioBound, 2> kRatioBoundNames{
    {{RatioBound::kSoft, "soft"}, {RatioBound::kHard, "hard"}}};
MIEN_ENUM_FUNCTIONS(RatioBound, kRatioBoundNames, ratio_bound_from_string, "ratio bound")

inline double bounded_log_ratio(double v, double max_darken, double max_brighten,
                                RatioBound bound) {
  const double b = v >= 0 ? max_brighten : max_darken, a = v >= 0 ? v : -v;
  double kept = a < b ? a : b;
  if (bound == RatioBound::kSoft && a > 0.5 * b) kept = b - b * b / (4 * a);
  return v >= 0 ? kept : -kept;
}

struct TextureModel {
  TextureFrame frame;
  std::vector<ExpressionTexture> expressions;
  InteriorReference interior_reference = InteriorReference::kEyeWhiteColour;
  // The bounds of the log ratio as learned (TextureLearnOptions) and as applied at any mu: a
  // ratio image at mu 3 darkens and brightens no further than at mu 1 where it reached them.
  // Tables written before the keys textures.ratio_max_darken/_brighten were learned with these.
  double max_darken = 0.15, max_brighten = 0.1;
  RatioBound ratio_bound = RatioBound::kSoft;
  bool empty() const { return expressions.empty(); }
  const ExpressionTexture* find(const std::string& name) const;  // null when absent
};

// The mean luma (8-bit units) of `photo` over the convex hull of `face`. Throws InvalidArgument
// for an empty photo or a hull outside it.
double face_luma(const cv::Mat& photo, const shape::Shape& face);

// The luma of the eye whites: the 80th percentile of the luma inside the scheme's right_eye and
// left_eye contours (face_luma where the scheme has none or they cover fewer than 12 pixels).
// Teeth are lit like the eye whites and, unlike the skin, are about as light on every face: an
// interior measured against the face's mean luma came out grey on dark skin.
double eye_white_luma(const cv::Mat& photo, const shape::Scheme& scheme, const shape::Shape& face);

// The colour of the eye whites (B, G, R; equal channels for a grey photo): the mean colour of the
// pixels inside the eye contours whose luma is at least eye_white_luma's 80th percentile; the
// face's mean colour over the hull of `face` where the eyes cover fewer than 12 pixels.
cv::Scalar eye_white_colour(const cv::Mat& photo, const shape::Scheme& scheme,
                            const shape::Shape& face);

// What a mouth interior is relative to in `photo`, per channel (B, G, R): the reference luma in
// every channel (kFace, kEyeWhites) or the eye whites' colour (kEyeWhiteColour).
cv::Scalar interior_reference_colour(InteriorReference reference, const cv::Mat& photo,
                                     const shape::Scheme& scheme, const shape::Shape& face);

}  // namespace mien::fap
