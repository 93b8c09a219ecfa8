// One expression (mesh, warp, ratio image, mouth fill) of a 1 MP face; and the whole synthesis for
// one 640x480 photo: detection and ASM fit, three expressions (eq 8, mesh,
// warp, mouth shading) and four portraits (eq 14), without file writing; on one core and on all.
// Run: build/bench/mien_bench_pipeline
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mien/core/parallel.hpp"
#include "mien/fap/fap_table_io.hpp"
#include "mien/fap/synthesis.hpp"
#include "mien/fap/texture_apply.hpp"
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

// One expression of the 1 MP demo face (its landmarks fitted once, outside the timing): the mesh,
// fold limit and warp alone (texture none), or with the learned ratio image and mouth interior.
void synthesis(benchmark::State& state, const std::string& expression,
               mien::fap::TextureMode mode) {
  const Fixture& f = fixture();
  static const cv::Mat face =
      cv::imread(kSource + "/data/samples/london_010_neutral.jpg", cv::IMREAD_COLOR);
  static const mien::shape::Shape neutral = [&] {
    mien::portrait::PipelineOptions o;
    o.stylize = false;
    o.expressions = {"happy"};
    mien::portrait::Pipeline p(f.table, &f.model, o);
    return p.run(face).frames.front().shape;
  }();
  const mien::fap::ApplyOptions mu;
  const auto target = mien::fap::apply_expression(f.table, f.table.find(expression), neutral, mu);
  const auto texture = mien::fap::texture_request(f.table, expression, mu, mode);
  mien::fap::SynthesisOptions options;
  options.fill_mouth = mode != mien::fap::TextureMode::kNone;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        mien::fap::synthesise_expression(face, f.table.scheme, neutral, target, options, &texture));
  }
  state.SetLabel("1024x1024 face, " + expression + ", texture " + mien::fap::to_string(mode));
}

void BM_SynthesisHappyGeometry(benchmark::State& s) {
  synthesis(s, "happy", mien::fap::TextureMode::kNone);
}
BENCHMARK(BM_SynthesisHappyGeometry)->Unit(benchmark::kMillisecond);
void BM_SynthesisHappyTextured(benchmark::State& s) {
  synthesis(s, "happy", mien::fap::TextureMode::kAll);
}
BENCHMARK(BM_SynthesisHappyTextured)->Unit(benchmark::kMillisecond);
void BM_SynthesisSurprisedTextured(benchmark::State& s) {
  synthesis(s, "surprised", mien::fap::TextureMode::kAll);
}
BENCHMARK(BM_SynthesisSurprisedTextured)->Unit(benchmark::kMillisecond);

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
