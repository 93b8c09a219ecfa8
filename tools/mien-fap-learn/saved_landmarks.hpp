// mien-fap-learn --save-landmarks and --overlay: the landmarks a table was learned from (given
// or fitted), as .pts files with a manifest that --set reads back, and drawn on their photos.
#pragma once

#include <string>
#include <vector>

#include "mien/fap/labelled_set.hpp"
#include "mien/shape/scheme.hpp"

namespace mien::fap_learn {

// One file name (without extension) per sample: <subject>_<expression>_<image stem>, characters
// other than letters, digits, '.', '-' and '_' as '_', and _2, _3 ... where two would coincide.
std::vector<std::string> sample_file_names(const std::vector<fap::LoadedSample>& samples);

// Throws cli::UsageError if a file the two options would write is one of the samples' images
// or landmark files, or one of the `sets` (a manifest), checked before any work.
void check_saved_outputs(const std::string& landmarks_dir, const std::string& overlay_dir,
                         const std::vector<fap::LoadedSample>& samples,
                         const std::vector<std::string>& sets);

// <dir>/<name>.pts for every sample with landmarks, and <dir>/landmarks.csv, a manifest
// (image,subject,expression,landmarks) of them. Throws IoError.
void save_landmarks(const std::string& dir, const std::vector<fap::LoadedSample>& samples);

// <dir>/<name>.jpg: each sample's photo with its landmarks drawn. An image that cannot be read
// is skipped with a line on stderr. Returns the number written.
int write_overlays(const std::string& dir, const std::vector<fap::LoadedSample>& samples,
                   const shape::Scheme& scheme, int threads);

}  // namespace mien::fap_learn
