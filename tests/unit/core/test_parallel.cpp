#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "mien/core/parallel.hpp"

namespace {

TEST(Parallel, EveryIndexOnceWhateverTheThreads) {
  for (int threads : {1, 2, 5}) {
    std::vector<int> hits(37, 0);
    mien::parallel_for(37, threads, [&](int i) { ++hits[i]; });
    for (int h : hits) EXPECT_EQ(h, 1) << threads << " threads";
  }
}

TEST(Parallel, TheFirstExceptionIsRethrownAfterAllStop) {
  std::atomic<int> ran{0};
  EXPECT_THROW(mien::parallel_for(20, 3,
                                  [&](int i) {
                                    ++ran;
                                    if (i == 4) throw std::runtime_error("item 4");
                                  }),
               std::runtime_error);
  EXPECT_GE(ran.load(), 1);
}

TEST(Parallel, ProgressCountsUpToTheTotalAndWorkersAreInRange) {
  std::vector<int> seen;
  std::vector<int> workers(12, -1);
  mien::parallel_for_progress(
      12, 2, "stage",
      [&](const std::string& stage, int done, int total) {
        EXPECT_EQ(stage, "stage");
        EXPECT_EQ(total, 12);
        seen.push_back(done);
      },
      [&](int i, int worker) { workers[i] = worker; });
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), 12);
  for (int w : workers) EXPECT_TRUE(w == 0 || w == 1);
}

TEST(Parallel, ResolveThreads) {
  EXPECT_EQ(mien::resolve_threads(3), 3);
  EXPECT_GE(mien::resolve_threads(0), 1);
}

}  // namespace
