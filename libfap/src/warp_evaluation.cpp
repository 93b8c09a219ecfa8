#include "mien/fap/warp_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <tuple>

#include "lip_contours.hpp"
#include "mien/core/image_io.hpp"
#include "mien/core/statistics.hpp"
#include "mien/fap/face_frame.hpp"
#include "mien/fap/image_similarity.hpp"
#include "mien/fap/synthesis.hpp"

namespace mien::fap {

namespace {

// The eye centres (midway between each eye's corners, its two points farthest apart, which
// closing or widening lids do not move) and the nose tip (the last point of the "nose_bridge"
// contour), as a shape.
shape::Shape eyes_and_nose(const shape::Scheme& scheme, const shape::Shape& s) {
  shape::Points p(3, 2);
  for (int k = 0; k < 2; ++k) {
    const std::vector<int>& eye = scheme.eyes.at(k);
    const auto [a, b] = detail::farthest_pair(s, eye);
    p.row(k) = 0.5 * (s.points().row(eye[a]) + s.points().row(eye[b]));
  }
  int tip = scheme.rigid_points.back();
  for (const auto& c : scheme.contours)
    if (c.name == "nose_bridge" && !c.points.empty()) tip = c.points.back();
  p.row(2) = s.points().row(tip);
  return shape::Shape(p);
}

// The lower face of `s`: the hull of the jaw points below the nose tip and of the nose base.
cv::Mat lower_face_mask(const shape::Scheme& scheme, const shape::Shape& s, cv::Size size) {
  const double tip_y = eyes_and_nose(scheme, s).y(2);
  std::vector<cv::Point> pts, hull;
  for (const auto& c : scheme.contours) {
    if (c.name != "jaw" && c.name != "nose_base") continue;
    for (int i : c.points)
      if (c.name == "nose_base" || s.y(i) >= tip_y)
        pts.emplace_back(int(std::lround(s.x(i))), int(std::lround(s.y(i))));
  }
  cv::Mat mask(size, CV_8U, cv::Scalar(0));
  if (pts.size() < 3) return mask;
  cv::convexHull(pts, hull);
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  return mask;
}

// The eyes and brows of `s`: the hull of the brow and eye contours' points and of the eye points
// moved down by the eye's height (the skin under the lower lids).
cv::Mat eyes_mask(const shape::Scheme& scheme, const shape::Shape& s, cv::Size size) {
  std::vector<cv::Point> pts, hull;
  for (const auto& c : scheme.contours) {
    const bool brow = c.name == "right_brow" || c.name == "left_brow";
    const bool eye = c.name == "right_eye" || c.name == "left_eye";
    if (!brow && !eye) continue;
    double top = 1e300, bottom = -1e300;
    for (int i : c.points) top = std::min(top, s.y(i)), bottom = std::max(bottom, s.y(i));
    for (int i : c.points) {
      pts.emplace_back(int(std::lround(s.x(i))), int(std::lround(s.y(i))));
      if (eye) pts.emplace_back(int(std::lround(s.x(i))), int(std::lround(s.y(i) + bottom - top)));
    }
  }
  cv::Mat mask(size, CV_8U, cv::Scalar(0));
  if (pts.size() < 3) return mask;
  cv::convexHull(pts, hull);
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  return mask;
}

cv::Mat warp_similar(const cv::Mat& image, const shape::Similarity& sim, cv::Size size) {
  const cv::Matx23d m(sim.a, -sim.b, sim.tx, sim.b, sim.a, sim.ty);
  cv::Mat out;
  cv::warpAffine(image, out, m, size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

void score_lower_face(const shape::Scheme& scheme, const cv::Mat& neutral,
                      const cv::Mat& synthesised, const shape::Shape& ns, const cv::Mat& real,
                      const shape::Shape& rs, ImageScore& s) {
  const shape::Similarity sim =
      shape::align_similarity(eyes_and_nose(scheme, rs), eyes_and_nose(scheme, ns));
  const cv::Mat real_aligned = warp_similar(real, sim, neutral.size());
  const cv::Mat mask = lower_face_mask(scheme, sim.apply(rs), neutral.size());
  if (cv::countNonZero(mask) < 16) return;
  s.lower_mad = masked_normalised_mad(synthesised, real_aligned, mask);
  s.lower_mad_baseline = masked_normalised_mad(neutral, real_aligned, mask);
  s.lower_ssim = masked_ssim(synthesised, real_aligned, mask);
  s.lower_ssim_baseline = masked_ssim(neutral, real_aligned, mask);
}

}  // namespace

ImageScore score_case_images(const shape::Scheme& scheme, const LosoCase& c, const cv::Mat& neutral,
                             const shape::Shape& ns, const cv::Mat& real, const shape::Shape& rs,
                             const SynthesisOptions& synthesis, const TextureRequest* texture) {
  ImageScore s;
  const Synthesis syn =
      synthesise_expression(neutral, scheme, ns, c.synthesised, synthesis, texture);
  s.folded = syn.folded;
  s.step = syn.step;
  s.limited = limited_points(syn);
  s.ratio_applied = syn.ratio_pixels > 0;
  s.interior_applied = syn.mouth.learned;
  const cv::Mat real_aligned = warp_similar(real, rigid_alignment(scheme, rs, ns), neutral.size());
  std::vector<cv::Point> pts, hull;
  for (int i = 0; i < c.real_aligned.size(); ++i)
    pts.emplace_back(int(std::lround(c.real_aligned.x(i))), int(std::lround(c.real_aligned.y(i))));
  cv::convexHull(pts, hull);
  cv::Mat mask(neutral.size(), CV_8U, cv::Scalar(0));
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  s.ssim = masked_ssim(syn.image, real_aligned, mask);
  s.ssim_baseline = masked_ssim(neutral, real_aligned, mask);
  s.psnr = masked_psnr(syn.image, real_aligned, mask);
  s.psnr_baseline = masked_psnr(neutral, real_aligned, mask);
  score_lower_face(scheme, neutral, syn.image, ns, real, rs, s);
  // The eyes with the real photo aligned on the rigid points (eye corners, nose), which the lids
  // do not move: aligned on the eye centres, a closing lid would shift the whole photo.
  const cv::Mat eyes = eyes_mask(scheme, c.real_aligned, neutral.size());
  if (cv::countNonZero(eyes) >= 16) {
    s.eyes_mad = masked_normalised_mad(syn.image, real_aligned, eyes);
    s.eyes_mad_baseline = masked_normalised_mad(neutral, real_aligned, eyes);
  }
  int k = 0;
  for (const char* name : {"right_eye", "left_eye"}) {
    const shape::Contour* eye = detail::contour_named(scheme, name);
    const int side = k++;
    if (!eye || eye->points.size() < 2) continue;
    const cv::Rect r = detail::eye_region(c.real_aligned, *eye, neutral.size());
    if (r.empty()) continue;
    cv::Mat region(neutral.size(), CV_8U, cv::Scalar(0));
    region(r).setTo(255);
    s.eye_mad[side] = masked_normalised_mad(syn.image, real_aligned, region);
    s.eye_mad_baseline[side] = masked_normalised_mad(neutral, real_aligned, region);
  }
  const cv::Rect box = cv::boundingRect(hull) & cv::Rect(0, 0, neutral.cols, neutral.rows);
  s.neutral = neutral(box).clone();
  s.synthesised = syn.image(box).clone();
  s.real = real_aligned(box).clone();
  return s;
}

namespace {

// Leave-one-subject-out tables learn their textures here, from the photos of the other subjects:
// one table per (subject, expression), shared by every mu.
using TexturedTables = std::map<std::pair<std::string, std::string>, std::shared_ptr<FapTable>>;

TexturedTables learn_held_out_textures(const std::vector<ScoredCase>& scored,
                                       const std::vector<LabelledShape>& set,
                                       const std::vector<cv::Mat>& photos,
                                       const WarpEvaluationOptions& options) {
  TexturedTables tables;
  for (const auto& s : scored) {
    const auto key = std::make_pair(s.c.subject, s.c.expression);
    if (!tables.count(key)) tables[key] = std::make_shared<FapTable>(*s.c.table);
  }
  std::vector<TexturedTables::value_type*> list;
  for (auto& t : tables) list.push_back(&t);
  parallel_for(int(list.size()), resolve_threads(options.threads), [&](int i) {
    std::vector<TexturePhoto> others;
    for (size_t k = 0; k < set.size(); ++k) {
      if (set[k].subject == list[i]->first.first || photos[k].empty()) continue;
      if (set[k].expression != "neutral" && set[k].expression != list[i]->first.second) continue;
      others.push_back({set[k].subject, set[k].expression, photos[k], set[k].shape});
    }
    TextureLearnOptions lo = options.texture_learning;
    lo.threads = 1;
    learn_textures(*list[i]->second, others, lo);
  });
  return tables;
}

}  // namespace

std::vector<ScoredCase> evaluate_warps(const shape::Scheme& scheme,
                                       const std::vector<LabelledShape>& set,
                                       const std::vector<std::string>& images,
                                       const FapTable* table, const WarpEvaluationOptions& options,
                                       const ProgressFn& progress) {
  if (images.size() != set.size())
    throw InvalidArgument("evaluate_warps: " + std::to_string(images.size()) + " photos for " +
                          std::to_string(set.size()) + " faces");
  std::vector<ScoredCase> scored;
  for (const ApplyOptions& mu : options.mu) {
    LosoOptions lo = options.loso;
    lo.apply = mu;
    const auto cases = table ? table_cases(*table, set, lo)
                             : leave_one_subject_out(scheme, set, lo, options.learn_from);
    for (const auto& c : cases) scored.push_back({c, mu, ImageScore(), "", int(scored.size()), 0});
  }
  for (ScoredCase& s : scored) s.places = int(scored.size());
  if (options.holds_subject) {
    std::vector<ScoredCase> held;
    for (ScoredCase& s : scored)
      if (options.holds_subject(s.c.subject)) held.push_back(std::move(s));
    scored = std::move(held);
  }
  // Every photo once; a photo that cannot be read fails only its cases.
  std::vector<cv::Mat> photos(set.size());
  std::vector<std::string> unreadable(set.size());
  parallel_for(int(set.size()), resolve_threads(options.threads), [&](int i) {
    try {
      photos[i] = read_image(images[i], cv::IMREAD_COLOR);
    } catch (const std::exception& e) {
      unreadable[i] = e.what();
    }
  });
  TexturedTables textured;
  if (!table && options.texture != TextureMode::kNone)
    textured = learn_held_out_textures(scored, options.learn_from ? *options.learn_from : set,
                                       photos, options);
  SynthesisOptions synthesis;
  synthesis.fill_mouth = options.texture != TextureMode::kNone;
  synthesis.eye_skin = options.eye_skin;
  parallel_for_progress(
      int(scored.size()), resolve_threads(options.threads), "warping", progress, [&](int i, int) {
        ScoredCase& s = scored[i];
        const int n = s.c.neutral_index, e = s.c.expressed_index;
        if (!unreadable[n].empty() || !unreadable[e].empty()) {
          s.error = unreadable[n].empty() ? unreadable[e] : unreadable[n];
          return;
        }
        try {
          const auto t = textured.find({s.c.subject, s.c.expression});
          const FapTable& used = t != textured.end() ? *t->second : *s.c.table;
          const TextureRequest texture =
              texture_request(used, s.c.expression, s.mu, options.texture);
          s.image = score_case_images(scheme, s.c, photos[n], set[n].shape, photos[e], set[e].shape,
                                      synthesis, &texture);
        } catch (const std::exception& ex) {
          s.error = ex.what();
        }
      });
  return scored;
}

Interval bootstrap_ratio_interval(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size())
    throw InvalidArgument("bootstrap_ratio_interval: " + std::to_string(a.size()) + " values for " +
                          std::to_string(b.size()));
  const int n = int(a.size());
  if (n < 2) return {};
  constexpr int kResamples = 2000;
  std::mt19937 random(20131);  // fixed: an interval is reproducible
  std::vector<double> ratios;
  ratios.reserve(kResamples);
  for (int r = 0; r < kResamples; ++r) {
    double sa = 0.0, sb = 0.0;
    for (int i = 0; i < n; ++i) {
      // mt19937's numbers are the same in every standard library; its distributions' are not.
      const int k = int(random() % unsigned(n));
      sa += a[k], sb += b[k];
    }
    ratios.push_back(sb > 0 ? sa / sb : 0.0);
  }
  std::sort(ratios.begin(), ratios.end());
  return {ratios[size_t(0.025 * (kResamples - 1))], ratios[size_t(0.975 * (kResamples - 1))]};
}

std::vector<WarpSummary> summarise_warps(const std::vector<ScoredCase>& cases,
                                         const std::vector<std::string>& regions) {
  using Key = std::tuple<std::string, double, double>;
  std::map<Key, WarpSummary> sums;
  // Per (expression, mu): each case's error and baseline per region, and lower-face figures.
  struct Values {
    std::map<std::string, std::vector<double>> error, baseline;
    std::vector<double> lower, lower_baseline, eyes, eyes_baseline;
  };
  std::map<Key, Values> values;
  for (const auto& s : cases) {
    const Key key{s.c.expression, s.mu.mu_x, s.mu.mu_y};
    WarpSummary& m = sums[key];
    Values& v = values[key];
    m.expression = s.c.expression;
    m.mu = s.mu;
    ++m.cases;
    for (const auto& r : regions) {
      m.error[r] += s.c.error.at(r), m.baseline[r] += s.c.baseline.at(r);
      v.error[r].push_back(s.c.error.at(r));
      v.baseline[r].push_back(s.c.baseline.at(r));
    }
    if (!s.error.empty()) continue;
    ++m.scored;
    m.foldovers += s.image.folded;
    m.limited_cases += !s.image.limited.empty();
    m.ssim += s.image.ssim, m.ssim_baseline += s.image.ssim_baseline;
    m.psnr += s.image.psnr, m.psnr_baseline += s.image.psnr_baseline;
    m.lower_mad += s.image.lower_mad, m.lower_mad_baseline += s.image.lower_mad_baseline;
    m.lower_ssim += s.image.lower_ssim, m.lower_ssim_baseline += s.image.lower_ssim_baseline;
    v.lower.push_back(s.image.lower_mad);
    v.lower_baseline.push_back(s.image.lower_mad_baseline);
    m.eyes_mad += s.image.eyes_mad, m.eyes_mad_baseline += s.image.eyes_mad_baseline;
    v.eyes.push_back(s.image.eyes_mad);
    v.eyes_baseline.push_back(s.image.eyes_mad_baseline);
    for (int e = 0; e < 2; ++e) {
      m.eye_mad[e] += s.image.eye_mad[e];
      m.eye_mad_baseline[e] += s.image.eye_mad_baseline[e];
    }
  }
  std::vector<WarpSummary> out;
  for (auto& [key, m] : sums) {
    const Values& v = values[key];
    for (const auto& r : regions) {
      m.error[r] /= m.cases, m.baseline[r] /= m.cases;
      m.error_sd[r] = sample_sd(v.error.at(r));
      m.ratio_ci[r] = bootstrap_ratio_interval(v.error.at(r), v.baseline.at(r));
    }
    const double k = std::max(1, m.scored);
    m.ssim /= k, m.ssim_baseline /= k, m.psnr /= k, m.psnr_baseline /= k;
    m.lower_mad /= k, m.lower_mad_baseline /= k, m.lower_ssim /= k, m.lower_ssim_baseline /= k;
    m.lower_mad_sd = sample_sd(v.lower);
    m.lower_mad_ratio_ci = bootstrap_ratio_interval(v.lower, v.lower_baseline);
    m.eyes_mad /= k, m.eyes_mad_baseline /= k;
    for (int e = 0; e < 2; ++e) m.eye_mad[e] /= k, m.eye_mad_baseline[e] /= k;
    m.eyes_mad_ratio_ci = bootstrap_ratio_interval(v.eyes, v.eyes_baseline);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace mien::fap
