// The whole synthesis for one 640x480 photo: detection and ASM fit, three expressions (eq 8, mesh,
// warp, mouth shading) and four portraits (eq 14), without file writing; on one core and on all.
// Run: build/bench/mien_bench_pipeline
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mien/core/parallel.hpp"
#include "mien/fap/fap_table_io.hpp"
#include "mien/portrait/pipeline.hpp"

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

// The pipeline mien-portrait runs, without reading and writing files.
void run_pipeline(benchmark::State& state, int threads) {
  const Fixture& f = fixture();
  mien::portrait::PipelineOptions options;
  options.threads = threads;
  mien::portrait::Pipeline pipeline(f.table, &f.model, options);
  for (auto _ : state) {
    try {
      benchmark::DoNotOptimize(pipeline.run(f.photo));
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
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
