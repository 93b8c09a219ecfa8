// Speed of the portrait and warp stages: the eq 14 filter on a 1 MP colour image (DCT and PCG
// solvers) beside OpenCV's own NPR filters, and the piecewise-affine warp per megapixel.
// Run: taskset -c 0 build/bench/mien_bench_stylize
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include "mien/fap/mesh.hpp"
#include "mien/fap/warp.hpp"
#include "mien/stylize/portrait_filter.hpp"

namespace {

const std::string kSource = MIEN_SOURCE_DIR;

cv::Mat sample_scaled(cv::Size size) {
  cv::Mat in = cv::imread(kSource + "/data/samples/astronaut.png", cv::IMREAD_COLOR), out;
  cv::resize(in, out, size, 0, 0, cv::INTER_CUBIC);
  return out;
}

// The sample scaled to about 1 MP (1000 x 1000).
const cv::Mat& megapixel() {
  static const cv::Mat m = sample_scaled({1000, 1000});
  return m;
}

void stylize_megapixel(benchmark::State& state, mien::stylize::SolverKind solver,
                       mien::stylize::ColourMode colour, const char* label) {
  mien::stylize::PortraitOptions o;
  o.solver.kind = solver;
  o.colour = colour;
  for (auto _ : state) benchmark::DoNotOptimize(mien::stylize::stylize(megapixel(), o));
  state.SetLabel(label);
}

void BM_StylizeDct(benchmark::State& state) {
  stylize_megapixel(state, mien::stylize::SolverKind::kDct, mien::stylize::ColourMode::kLuminance,
                    "1 MP colour, luminance");
}
BENCHMARK(BM_StylizeDct)->Unit(benchmark::kMillisecond);

// A 3:2 photo of 1024 x 683: 683 is prime, a length cv::dct is slow on (doubled, 1366 = 2 x 683:
// 30 times a row of 1024), so the solve runs on a mirrored pad to 720 rows.
void BM_StylizeDctAwkwardSize(benchmark::State& state) {
  static const cv::Mat photo = sample_scaled({1024, 683});
  mien::stylize::PortraitOptions o;
  o.solver.kind = mien::stylize::SolverKind::kDct;
  for (auto _ : state) benchmark::DoNotOptimize(mien::stylize::stylize(photo, o));
  state.SetLabel("1024 x 683 colour, luminance");
}
BENCHMARK(BM_StylizeDctAwkwardSize)->Unit(benchmark::kMillisecond);

void BM_StylizeDctPerChannel(benchmark::State& state) {
  stylize_megapixel(state, mien::stylize::SolverKind::kDct, mien::stylize::ColourMode::kPerChannel,
                    "1 MP colour, per channel");
}
BENCHMARK(BM_StylizeDctPerChannel)->Unit(benchmark::kMillisecond);

void BM_StylizePcg(benchmark::State& state) {
  stylize_megapixel(state, mien::stylize::SolverKind::kPcg, mien::stylize::ColourMode::kLuminance,
                    "1 MP colour, luminance");
}
BENCHMARK(BM_StylizePcg)->Unit(benchmark::kMillisecond);

void BM_OpenCvStylization(benchmark::State& state) {
  cv::Mat out;
  for (auto _ : state) cv::stylization(megapixel(), out);
  state.SetLabel("1 MP colour, cv::stylization defaults");
}
BENCHMARK(BM_OpenCvStylization)->Unit(benchmark::kMillisecond);

void BM_OpenCvPencilSketch(benchmark::State& state) {
  cv::Mat grey, colour;
  for (auto _ : state) cv::pencilSketch(megapixel(), grey, colour);
  state.SetLabel("1 MP colour, cv::pencilSketch defaults");
}
BENCHMARK(BM_OpenCvPencilSketch)->Unit(benchmark::kMillisecond);

// Every triangle of a mesh of 68 jittered points over the whole image moves.
void BM_WarpMegapixel(benchmark::State& state) {
  const cv::Mat& img = megapixel();
  cv::RNG rng(7);
  mien::shape::Shape s(68);
  for (int i = 0; i < 68; ++i) s.set(i, rng.uniform(50.0, 950.0), rng.uniform(50.0, 950.0));
  const auto mesh = mien::fap::build_mesh(s, img.size());
  auto to = mesh.vertices;
  for (int i = 0; i < 68; ++i) to[i] += cv::Point2d(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
  for (auto _ : state) benchmark::DoNotOptimize(mien::fap::warp_piecewise_affine(img, mesh, to));
  state.SetLabel("1 MP colour, all triangles moved");
}
BENCHMARK(BM_WarpMegapixel)->Unit(benchmark::kMillisecond);

}  // namespace
