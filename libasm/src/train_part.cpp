#include "mien/shape/train_part.hpp"

#include <map>
#include <set>

#include "mien/core/digest.hpp"
#include "mien/core/error.hpp"

namespace mien::shape {

std::string list_digest(const std::vector<ListEntry>& entries) {
  std::string all;
  for (const ListEntry& e : entries) all += e.image + '\n';
  return fnv1a_hex(all);
}

TrainingPart collect_part(const std::vector<ListEntry>& entries, const std::vector<size_t>& indices,
                          int part, int parts, const Scheme& scheme, const TrainOptions& options,
                          const ProgressFn& progress) {
  if (part < 1 || part > parts)
    throw InvalidArgument("collect_part: part " + std::to_string(part) + " of " +
                          std::to_string(parts));
  std::vector<ListEntry> mine;
  for (size_t i : indices) {
    if (i >= entries.size()) throw InvalidArgument("collect_part: an index beyond the list");
    mine.push_back(entries[i]);
  }
  TrainingPart out;
  out.part = part;
  out.parts = parts;
  out.n_listed = int(entries.size());
  out.list_digest = list_digest(entries);
  out.options = options.describe();
  out.scheme = scheme.name;
  out.samples = collect_samples(mine, scheme, options, progress);
  for (int& at : out.samples.used_at) at = int(indices[at]);
  for (int& at : out.samples.skipped_at) at = int(indices[at]);
  return out;
}

namespace {

// Refuses a part that is not of the run `first` belongs to (or that the merge would not make).
void check_same_run(const TrainingPart& p, const std::string& name, const TrainingPart& first,
                    const std::string& first_name, const Scheme& scheme,
                    const TrainOptions& options) {
  const auto refuse = [&](const std::string& why) { throw FormatError(name + ": " + why); };
  if (p.parts != first.parts)
    refuse("part of " + std::to_string(p.parts) + " parts, " + first_name + " of " +
           std::to_string(first.parts));
  if (p.list_digest != first.list_digest || p.n_listed != first.n_listed)
    refuse("a part of another list than " + first_name);
  if (p.scheme != scheme.name || p.samples.profiles.points != scheme.n_points)
    refuse("sampled with the scheme '" + p.scheme + "', the merge uses '" + scheme.name + "'");
  if (p.options != options.describe())
    refuse("sampled with other options (" + p.options + ") than the merge's (" +
           options.describe() + "): give the merge the options of the parts");
}

}  // namespace

TrainingSamples merge_parts(const std::vector<TrainingPart>& parts,
                            const std::vector<std::string>& names, const Scheme& scheme,
                            const TrainOptions& options) {
  if (parts.empty() || names.size() != parts.size())
    throw InvalidArgument("merge_parts: no parts, or not one name per part");
  std::map<int, size_t> by_number;
  for (size_t i = 0; i < parts.size(); ++i) {
    check_same_run(parts[i], names[i], parts[0], names[0], scheme, options);
    const auto [seen, fresh] = by_number.emplace(parts[i].part, i);
    if (!fresh)
      throw FormatError(names[i] + ": part " + std::to_string(parts[i].part) + " of " +
                        std::to_string(parts[i].parts) + " again (also " + names[seen->second] +
                        ")");
  }
  for (int k = 1; k <= parts[0].parts; ++k)
    if (!by_number.count(k))
      throw FormatError(names[0] + ": part " + std::to_string(k) + " of " +
                        std::to_string(parts[0].parts) + " is not given");
  // Every image of the list in exactly one part, as used or skipped.
  const int n = parts[0].n_listed;
  std::vector<const TrainingSample*> used(n, nullptr);
  std::vector<const SkippedSample*> skipped(n, nullptr);
  std::vector<char> missed(n, 0);
  TrainingSamples out;
  out.n_listed = n;
  out.profiles = ProfileStatistics(options.profile, scheme.n_points);
  for (size_t i = 0; i < parts.size(); ++i) {
    const TrainingSamples& s = parts[i].samples;
    if (s.used_at.size() != s.used.size() || s.skipped_at.size() != s.skipped.size())
      throw InvalidArgument("merge_parts: " + names[i] + " has no place for every image");
    const std::set<std::string> part_missed(s.detector_missed.begin(), s.detector_missed.end());
    const auto take = [&](int at) {
      if (at < 0 || at >= n || used[at] || skipped[at])
        throw FormatError(names[i] + ": image " + std::to_string(at) +
                          " of the list is beyond it or in another part too");
    };
    for (size_t u = 0; u < s.used.size(); ++u) {
      take(s.used_at[u]);
      used[s.used_at[u]] = &s.used[u];
      missed[s.used_at[u]] = part_missed.count(s.used[u].image) ? 1 : 0;
    }
    for (size_t k = 0; k < s.skipped.size(); ++k) {
      take(s.skipped_at[k]);
      skipped[s.skipped_at[k]] = &s.skipped[k];
    }
    try {
      out.profiles += s.profiles;
    } catch (const InvalidArgument&) {
      throw FormatError(names[i] + ": profile statistics of other sizes than the merge's");
    }
  }
  for (int at = 0; at < n; ++at) {
    if (used[at]) {
      out.used.push_back(*used[at]);
      out.used_at.push_back(at);
      if (missed[at]) out.detector_missed.push_back(used[at]->image);
    } else if (skipped[at]) {
      out.skipped.push_back(*skipped[at]);
      out.skipped_at.push_back(at);
    } else {
      throw FormatError(names[0] + ": image " + std::to_string(at) +
                        " of the list is in no part (were all parts made from one list?)");
    }
  }
  return out;
}

}  // namespace mien::shape
