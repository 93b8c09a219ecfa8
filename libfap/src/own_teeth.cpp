// The cavity under a person's own upper teeth (own_teeth.hpp).
#include "own_teeth.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "lip_contours.hpp"

namespace mien::fap::detail {
namespace {

// The cavity under a person's own upper teeth: darkest in their shadow, lighter towards the lower
// lip (the tongue and the lip's wet inside), in the lips' tone.
constexpr double kUnderTeethShade = 0.14;
constexpr double kAboveLowerLipShade = 0.7;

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
  ContourFrame f;
  std::vector<Eigen::Vector2d> upper, lower;  // the lips' (u, v) profiles (ContourFrame::profile)
  double length = 0;
};

LipFrame lip_frame(const shape::Shape& s, const std::vector<int>& idx, int a, int b,
                   bool first_is_upper) {
  LipFrame l;
  l.f = contour_frame(s, idx, a, b);
  l.upper = l.f.profile(first_is_upper ? l.f.chain1 : l.f.chain2);
  l.lower = l.f.profile(first_is_upper ? l.f.chain2 : l.f.chain1);
  l.length = (s.points().row(idx[b]) - s.points().row(idx[a])).norm();
  return l;
}

}  // namespace

int part_own_teeth(cv::Mat& warped, const cv::Mat& photo, const shape::Shape& neutral,
                   const shape::Shape& expressed, const shape::Contour& inner,
                   const shape::Contour* outer, const cv::Scalar& tone, const MouthRegion& m) {
  const auto& idx = inner.points;
  auto [a, b] = farthest_pair(neutral, idx);
  if (neutral.x(idx[a]) > neutral.x(idx[b])) std::swap(a, b);
  const ContourFrame probe = contour_frame(neutral, idx, a, b);
  if (probe.chain1.empty() || probe.chain2.empty()) return 0;
  const bool first_is_upper = first_chain_is_upper(probe, neutral, outer);
  const LipFrame n = lip_frame(neutral, idx, a, b, first_is_upper);
  const LipFrame e = lip_frame(expressed, idx, a, b, first_is_upper);
  if (n.length <= 0 || e.length <= 0) return 0;
  const auto v_at = &ContourFrame::v_at;
  const int channels = warped.channels();
  // The cavity's weight and its premultiplied colour, feathered before they are laid on.
  cv::Mat alpha(m.box.size(), CV_32F, cv::Scalar(0)), dark(m.box.size(), CV_32FC3, cv::Scalar(0));
  int changed = 0;
  double deepest = 0;  // the cavity's largest height, px
  // The cavity reaches down to the lower lip's curve through its points, not to their chords,
  // whose corners drew a jagged band: a little beyond the polygon, into the warped lip.
  cv::Mat reach;
  cv::dilate(m.opening, reach, cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7}));
  for (int y = 0; y < m.box.height; ++y) {
    const uchar* open = m.opening.ptr<uchar>(y);
    const uchar* near = reach.ptr<uchar>(y);
    uchar* px = warped.ptr<uchar>(y + m.box.y) + m.box.x * channels;
    for (int x = 0; x < m.box.width; ++x) {
      if (!near[x]) continue;
      const Eigen::RowVector2d d = Eigen::RowVector2d(x + m.box.x, y + m.box.y) - e.f.o;
      const double u = d.dot(e.f.u), v = d.dot(e.f.v);
      const double up_e = v_at(e.upper, u);
      const double low_e = std::max(v_at(e.lower, u), ContourFrame::smooth_v_at(e.lower, u));
      if (!open[x] && (u <= 0 || u >= e.length || v >= low_e || v <= up_e)) continue;
      const double un = std::clamp(u / e.length, 0.0, 1.0) * n.length;
      const double up_n = v_at(n.upper, un), low_n = v_at(n.lower, un);
      const double h_n = std::max(0.0, low_n - up_n), extra = (low_e - up_e) - h_n;
      if (extra < kMinOpeningHeight) continue;  // hardly wider here: the warp is right
      deepest = std::max(deepest, extra);
      // The neutral opening at its own height under the upper lip, then the cavity down to the
      // lower lip, reached over 1.5 px below the teeth.
      const double below = v - up_e, into = below - h_n;
      if (!open[x] && into < 1.5) continue;  // beyond the polygon only the cavity itself
      if (open[x]) {
        const double vn = up_n + std::clamp(below, 0.0, std::max(0.0, h_n - 0.5));
        const Eigen::RowVector2d q = n.f.o + un * n.f.u + vn * n.f.v;
        const cv::Vec3d teeth = sample(photo, q.x(), q.y());
        for (int c = 0; c < channels; ++c)
          px[x * channels + c] = cv::saturate_cast<uchar>(teeth[std::min(c, 2)]);
      }
      const float w = float(std::clamp(into / 1.5, 0.0, 1.0));
      const double t = std::clamp(into / extra, 0.0, 1.0);  // 0 under the teeth, 1 at the lip
      const double shade = kUnderTeethShade + (kAboveLowerLipShade - kUnderTeethShade) * t * t;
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

}  // namespace mien::fap::detail
