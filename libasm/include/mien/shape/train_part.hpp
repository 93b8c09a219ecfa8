// Training on many machines (mien-asm-train --shard K/N and --merge, docs/cli.md "Batches on a
// cluster"). The costly half of training, reading every image and sampling its descriptors, is
// split into parts; a part keeps the shapes of its images with their places in the whole list
// and the exact sums of their descriptors (profile_statistics.hpp). The parts of one list merge
// into the samples of one run, so that the merged model is the one run's model byte for byte.
// Thread-safety: pure functions.
#pragma once

#include <string>
#include <vector>

#include "mien/shape/train.hpp"

namespace mien::shape {

struct TrainingPart {
  int part = 1, parts = 1;  // part `part` of `parts`
  int n_listed = 0;         // images in the whole list
  std::string list_digest;  // list_digest() of the whole list
  std::string options;      // TrainOptions::describe() of the run that sampled it
  std::string scheme;       // the scheme's name
  // The part's images; samples.n_listed: how many the part holds; used_at and skipped_at count
  // in the whole list.
  TrainingSamples samples;
};

// The digest of a list's image paths, in order: parts of one list carry the same.
std::string list_digest(const std::vector<ListEntry>& entries);

// The samples of entries[indices] (collect_samples), as part `part` of `parts` of `entries`.
TrainingPart collect_part(const std::vector<ListEntry>& entries, const std::vector<size_t>& indices,
                          int part, int parts, const Scheme& scheme, const TrainOptions& options,
                          const ProgressFn& progress = nullptr);

// The samples of the whole list from all its parts (in any order; names[i] names parts[i] in
// errors). Throws FormatError naming the part if the parts do not make one list exactly once
// (another list, another number of parts, a part missing or twice, an image in two parts) or
// were sampled with other options or another scheme than `options` and `scheme`.
TrainingSamples merge_parts(const std::vector<TrainingPart>& parts,
                            const std::vector<std::string>& names, const Scheme& scheme,
                            const TrainOptions& options);

// The part file (YAML, format mien.train_part, docs/formats.md). save writes atomically; load
// throws IoError or FormatError naming the file.
void save_training_part(const std::string& path, const TrainingPart& part);
TrainingPart load_training_part(const std::string& path);

}  // namespace mien::shape
