// The main() of every benchmark: measured under the tools' memory policy
// (mien/core/memory_policy.hpp), so that the figures are the tools' figures.
#include <benchmark/benchmark.h>

#include "mien/core/memory_policy.hpp"

int main(int argc, char** argv) {
  mien::keep_freed_memory();
  mien::use_pooled_image_buffers();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
