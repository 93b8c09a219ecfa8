#include "shard.hpp"

#include <cstdint>
#include <regex>

#include "cli.hpp"
#include "mien/core/digest.hpp"
#include "mien/shape/landmark_io.hpp"

namespace mien::cli {

bool Shard::holds(const std::string& path) const {
  if (n == 1) return true;
  const uint64_t d = std::stoull(fnv1a_hex(shape::file_stem(path)), nullptr, 16);
  return int(d % uint64_t(n)) == k - 1;
}

Shard parse_shard(const std::string& text) {
  static const std::regex form("([0-9]{1,6})/([0-9]{1,6})");
  std::smatch m;
  if (!std::regex_match(text, m, form))
    throw UsageError("--shard " + text + ": give K/N, part K of N (for example 2/8)");
  Shard s{std::stoi(m[1]), std::stoi(m[2])};
  if (s.n < 1 || s.n > 100000 || s.k < 1 || s.k > s.n)
    throw UsageError("--shard " + text + ": K must be in 1..N and N in 1..100000");
  return s;
}

std::vector<size_t> shard_indices(const Shard& shard, const std::vector<std::string>& paths) {
  std::vector<size_t> kept;
  for (size_t i = 0; i < paths.size(); ++i)
    if (shard.holds(paths[i])) kept.push_back(i);
  return kept;
}

}  // namespace mien::cli
