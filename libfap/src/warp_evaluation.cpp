#include "mien/fap/warp_evaluation.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tuple>

#include "mien/core/image_io.hpp"
#include "mien/fap/face_frame.hpp"
#include "mien/fap/image_similarity.hpp"
#include "mien/fap/synthesis.hpp"

namespace mien::fap {

ImageScore score_case_images(const shape::Scheme& scheme, const LosoCase& c, const cv::Mat& neutral,
                             const shape::Shape& ns, const cv::Mat& real, const shape::Shape& rs) {
  ImageScore s;
  const Synthesis syn = synthesise_expression(neutral, scheme, ns, c.synthesised);
  s.folded = syn.folded;
  s.step = syn.step;
  s.limited = limited_points(syn);
  const auto sim = rigid_alignment(scheme, rs, ns);
  const cv::Matx23d m(sim.a, -sim.b, sim.tx, sim.b, sim.a, sim.ty);
  cv::Mat real_aligned;
  cv::warpAffine(real, real_aligned, m, neutral.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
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
  const cv::Rect box = cv::boundingRect(hull) & cv::Rect(0, 0, neutral.cols, neutral.rows);
  s.neutral = neutral(box).clone();
  s.synthesised = syn.image(box).clone();
  s.real = real_aligned(box).clone();
  return s;
}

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
    const auto cases =
        table ? table_cases(*table, set, lo) : leave_one_subject_out(scheme, set, lo);
    for (const auto& c : cases) scored.push_back({c, mu, ImageScore(), ""});
  }
  parallel_for_progress(
      int(scored.size()), resolve_threads(options.threads), "warping", progress, [&](int i, int) {
        ScoredCase& s = scored[i];
        try {
          const int n = s.c.neutral_index, e = s.c.expressed_index;
          s.image =
              score_case_images(scheme, s.c, read_image(images[n], cv::IMREAD_COLOR), set[n].shape,
                                read_image(images[e], cv::IMREAD_COLOR), set[e].shape);
        } catch (const std::exception& ex) {
          s.error = ex.what();
        }
      });
  return scored;
}

std::vector<WarpSummary> summarise_warps(const std::vector<ScoredCase>& cases,
                                         const std::vector<std::string>& regions) {
  std::map<std::tuple<std::string, double, double>, WarpSummary> sums;
  for (const auto& s : cases) {
    WarpSummary& m = sums[{s.c.expression, s.mu.mu_x, s.mu.mu_y}];
    m.expression = s.c.expression;
    m.mu = s.mu;
    ++m.cases;
    for (const auto& r : regions)
      m.error[r] += s.c.error.at(r), m.baseline[r] += s.c.baseline.at(r);
    if (!s.error.empty()) continue;
    ++m.scored;
    m.foldovers += s.image.folded;
    m.limited_cases += !s.image.limited.empty();
    m.ssim += s.image.ssim, m.ssim_baseline += s.image.ssim_baseline;
    m.psnr += s.image.psnr, m.psnr_baseline += s.image.psnr_baseline;
  }
  std::vector<WarpSummary> out;
  for (auto& [_, m] : sums) {
    for (const auto& r : regions) m.error[r] /= m.cases, m.baseline[r] /= m.cases;
    const double k = std::max(1, m.scored);
    m.ssim /= k, m.ssim_baseline /= k, m.psnr /= k, m.psnr_baseline /= k;
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace mien::fap
