// --shard K/N: one of N parts of a batch, for running a batch on many machines (docs/cli.md,
// "Batches on a cluster"). An input belongs to part 1 + (digest of its file stem) mod N, so that
// every input lands in exactly one part whatever the order, the paths or the number of the other
// inputs, and the parts' outputs (named by the stems) together are one run's outputs.
#pragma once

#include <string>
#include <vector>

namespace mien::cli {

struct Shard {
  int k = 1, n = 1;  // part k of n, 1 <= k <= n
  bool holds(const std::string& path) const;
};

// "K/N"; throws UsageError for anything else (K or N not a whole number, K outside 1..N, N
// above 100000).
Shard parse_shard(const std::string& text);

// The indices of `paths` that `shard` holds, in their order.
std::vector<size_t> shard_indices(const Shard& shard, const std::vector<std::string>& paths);

}  // namespace mien::cli
