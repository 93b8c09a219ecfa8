// Applying expression textures (texture_apply.hpp).
#include "mien/fap/texture_apply.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"
#include "mien/fap/texture_learn.hpp"

namespace mien::fap {
namespace {

std::vector<cv::Point2d> points_of(const shape::Shape& s) {
  std::vector<cv::Point2d> p;
  for (int i = 0; i < s.size(); ++i) p.push_back(s.point(i));
  return p;
}

void check_request(const Mesh& mesh, const shape::Shape& expressed, const TextureRequest& r) {
  if (int(r.canonical.size()) != mesh.n_landmarks || expressed.size() != mesh.n_landmarks)
    throw InvalidArgument("texture: the canonical and expression shapes do not fit the mesh");
}

// How far a pixel is into the photo's clipping, 0 (its brightest channel at most kClipFadeFrom) to
// 1 (at 255). A clipped pixel hides how bright the skin under it is, and its colour is washed
// out: darkened by the ratio it keeps that colour and turns into a grey or bluish stain beside the
// warmer unclipped skin (HELEN 1240746154_1's and 2195358708_1's cheeks), where real shading of
// such skin would mostly stay above the clip. So darkening fades out over the top of the range.
constexpr int kClipFadeFrom = 239;
double clipped_share(const uchar* p, int channels) {
  int top = 0;
  for (int c = 0; c < channels && c < 3; ++c) top = std::max(top, int(p[c]));
  return std::clamp((top - kClipFadeFrom) / double(255 - kClipFadeFrom), 0.0, 1.0);
}

}  // namespace

TextureRequest texture_request(const FapTable& table, const std::string& expression,
                               const ApplyOptions& mu, TextureMode mode) {
  TextureRequest r;
  const ExpressionTexture* t = table.textures.find(expression);
  if (!t || mode == TextureMode::kNone) return r;
  r.frame = &table.textures.frame;
  r.texture = t;
  r.interior_reference = table.textures.interior_reference;
  r.canonical = r.frame->to_pixels(canonical_expression(table, table.find(expression)));
  r.strength = 0.5 * (mu.mu_x + mu.mu_y);
  r.max_darken = table.textures.max_darken;
  r.max_brighten = table.textures.max_brighten;
  r.ratio_bound = table.textures.ratio_bound;
  r.ratio = (mode == TextureMode::kAll || mode == TextureMode::kRatio) && !t->log_ratio.empty();
  r.interior = (mode == TextureMode::kAll || mode == TextureMode::kMouth) && !t->interior.empty();
  return r;
}

int apply_ratio_image(cv::Mat& warped, const Mesh& mesh, const shape::Shape& expressed,
                      const TextureRequest& r) {
  if (!r.texture || !r.ratio || r.strength == 0.0) return 0;
  check_request(mesh, expressed, r);
  if (warped.depth() != CV_8U) throw InvalidArgument("apply_ratio_image: the photo must be 8-bit");
  const cv::Rect box = (cv::boundingRect(expressed.to_cv()) + cv::Size(2, 2)) &
                       cv::Rect(0, 0, warped.cols, warped.rows);
  if (box.area() == 0) return 0;
  const FrameWarp w = warp_between_frames(r.texture->log_ratio, landmark_triangles(mesh),
                                          r.canonical, points_of(expressed), box);
  const int channels = warped.channels();
  int changed = 0;
  for (int y = 0; y < box.height; ++y) {
    const float* l = w.image.ptr<float>(y);
    uchar* px = warped.ptr<uchar>(y + box.y) + box.x * channels;
    for (int x = 0; x < box.width; ++x) {
      if (l[x] == 0.f) continue;
      // Bounded as learned: at a large mu the ratio's noise and the lighting of the set it was
      // learned from (white patches under sleepy eyes, dark smears on a winking cheek) would
      // grow without end.
      double log_f =
          bounded_log_ratio(r.strength * l[x], r.max_darken, r.max_brighten, r.ratio_bound);
      uchar* p = px + x * channels;
      if (log_f < 0.0) log_f *= 1.0 - clipped_share(p, channels);
      const double f = std::exp(log_f);
      // The ratio is of luma: the luma is scaled and the colour differences kept (the same offset
      // on every channel), so that shading keeps the skin's colour. Scaling every channel alike
      // turned shaded skin grey-green.
      const double luma = channels >= 3 ? 0.114 * p[0] + 0.587 * p[1] + 0.299 * p[2] : double(p[0]);
      double diff[3] = {0, 0, 0}, low = 0, high = 255;
      for (int c = 0; c < channels && c < 3; ++c) {
        diff[c] = p[c] - luma;
        low = std::max(low, -diff[c]);
        high = std::min(high, 255 - diff[c]);
      }
      // The new luma stops where a channel would leave [0, 255], so that the colour stays whole:
      // clipping that channel alone turned a brightened highlight cyan, and shrinking the colour
      // differences to fit (gamut.hpp) turned Yale's surprise brightening on warm, light skin
      // into pale patches (HELEN 1063957157_1's upper lip, 2026-12-19).
      const double target = std::clamp(f * luma, std::min(low, luma), std::max(high, luma));
      bool any = false;
      for (int c = 0; c < channels; ++c) {
        const uchar nv = cv::saturate_cast<uchar>(target + diff[std::min(c, 2)]);
        any |= nv != p[c];
        p[c] = nv;
      }
      changed += any;
    }
  }
  return changed;
}

FrameWarp interior_in_photo(const Mesh& mesh, const shape::Shape& expressed,
                            const TextureRequest& r, cv::Rect box) {
  if (!r.texture || !r.interior) return FrameWarp{};
  check_request(mesh, expressed, r);
  std::vector<cv::Point2d> from = r.canonical;
  for (auto& p : from) p -= cv::Point2d(r.texture->interior_box.tl());
  return warp_between_frames(r.texture->interior, landmark_triangles(mesh), from,
                             points_of(expressed), box);
}

}  // namespace mien::fap
