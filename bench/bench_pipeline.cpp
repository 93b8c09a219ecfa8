// The whole synthesis for one 640x480 photo: detection and ASM fit, three expressions (eq 8, mesh,
// warp, mouth shading) and four portraits (eq 14), without file writing; on one core and on all.
// Run: build/bench/mien_bench_pipeline
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mien/fap/fap_table.hpp"
#include "mien/fap/synthesis.hpp"
#include "mien/core/memory_policy.hpp"
#include "mien/core/parallel.hpp"
#include "mien/shape/landmarker.hpp"
#include "mien/stylize/portrait_filter.hpp"

namespace {

const std::string kSource = MIEN_SOURCE_DIR;

struct Fixture {
  mien::shape::AsmModel model = mien::shape::load_model(kSource + "/models/asm_helen68.yml");
  mien::fap::FapTable table = mien::fap::load_fap_table(kSource + "/models/fap_default.yml");
  cv::Mat photo;
  Fixture() {
    // The sample's upper 512x384 scaled to 640x480.
    const cv::Mat in = cv::imread(kSource + "/data/samples/astronaut.png", cv::IMREAD_COLOR);
    cv::resize(in(cv::Rect(0, 0, 512, 384)), photo, cv::Size(640, 480), 0, 0, cv::INTER_CUBIC);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void run_pipeline(benchmark::State& state, int threads) {
  const Fixture& f = fixture();
  const mien::shape::FaceDetector detector(f.model.detector);
  const std::vector<std::string> expressions = {"happy", "sad", "surprised"};
  for (auto _ : state) {
    cv::Mat gray;
    cv::cvtColor(f.photo, gray, cv::COLOR_BGR2GRAY);
    const auto located = mien::shape::locate_landmarks(f.model, detector, gray);
    if (!located.fit) {
      state.SkipWithError("no face found");
      return;
    }
    std::vector<cv::Mat> photos = {f.photo};
    for (const auto& e : expressions) {
      const auto target =
          mien::fap::apply_expression(f.table, f.table.find(e), located.fit->shape, {1.0, 1.0});
      photos.push_back(
          mien::fap::synthesise_expression(f.photo, f.table.scheme, located.fit->shape, target)
              .image);
    }
    std::vector<cv::Mat> portraits(photos.size());
    mien::parallel_for(int(photos.size()), threads,
                       [&](int i) { portraits[i] = mien::stylize::stylize(photos[i]).image; });
    benchmark::DoNotOptimize(portraits);
  }
  state.SetLabel("640x480: landmarks, 3 expressions, 4 portraits");
}

void BM_PipelineOneThread(benchmark::State& state) { run_pipeline(state, 1); }
BENCHMARK(BM_PipelineOneThread)->Unit(benchmark::kMillisecond);

void BM_PipelineAllThreads(benchmark::State& state) {
  run_pipeline(state, mien::resolve_threads(0));
}
BENCHMARK(BM_PipelineAllThreads)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  mien::keep_freed_memory();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
