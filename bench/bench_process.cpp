// A one-shot portrait as a user runs it: the whole mien-stylize process on a 1 MP photo (start-up,
// reading, the filter, writing the PNG) beside a program doing the same with cv::stylization, in
// the same run; and the image reading and writing alone.
// Run: taskset -c 0 build/bench/mien_bench_process (children inherit the one core)
#include <benchmark/benchmark.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mien/core/image_codecs.hpp"
#include "mien/core/image_io.hpp"

extern char** environ;

namespace {

const std::string kPhoto = std::string(MIEN_SOURCE_DIR) + "/data/samples/london_010_neutral.jpg";

std::string output_path(const char* name) {
  const char* tmp = std::getenv("TMPDIR");
  return std::string(tmp ? tmp : "/tmp") + "/mien_bench_" + name + "_" + std::to_string(getpid()) +
         ".png";
}

// Runs the program to its end; a failed run stops the benchmark with an error.
void run_program(benchmark::State& state, std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  int status = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0 ||
      waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    state.SkipWithError(("failed: " + args[0]).c_str());
}

void BM_StylizeProcess(benchmark::State& state) {
  const std::string out = output_path("stylize");
  for (auto _ : state) run_program(state, {MIEN_STYLIZE_PROGRAM, "-q", kPhoto, out});
  std::remove(out.c_str());
  state.SetLabel("1 MP photo, whole process: mien-stylize defaults");
}
BENCHMARK(BM_StylizeProcess)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OpenCvStylizationProcess(benchmark::State& state) {
  const std::string out = output_path("opencv");
  for (auto _ : state) run_program(state, {OPENCV_STYLIZATION_PROGRAM, kPhoto, out});
  std::remove(out.c_str());
  state.SetLabel("1 MP photo, whole process: cv::stylization defaults");
}
BENCHMARK(BM_OpenCvStylizationProcess)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReadJpeg(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(mien::read_image(kPhoto, 1));
  state.SetLabel("1 MP JPEG, colour");
}
BENCHMARK(BM_ReadJpeg)->Unit(benchmark::kMillisecond);

void BM_WritePng(benchmark::State& state) {
  const cv::Mat photo = mien::read_image(kPhoto, 1);
  for (auto _ : state) benchmark::DoNotOptimize(mien::encode_png(photo, 1));
  state.SetLabel("1 MP colour, zlib level 1 (the tools' PNG)");
}
BENCHMARK(BM_WritePng)->Unit(benchmark::kMillisecond);

}  // namespace
