#include "saved_landmarks.hpp"

#include <cctype>
#include <filesystem>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "../common/cli.hpp"
#include "../common/draw.hpp"
#include "../common/plot.hpp"
#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/core/parallel.hpp"
#include "mien/shape/landmark_io.hpp"

namespace fs = std::filesystem;

namespace mien::fap_learn {
namespace {

std::string file_safe(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool plain =
        std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_';
    out += plain ? c : '_';
  }
  return out;
}

// A manifest cell: the manifest reader splits at commas and knows no quotes.
std::string manifest_cell(const std::string& cell, const std::string& what) {
  if (cell.find_first_of(",\n\r") != std::string::npos)
    throw IoError(what + " '" + cell + "' holds a comma or a line break: it cannot be a cell of " +
                  "landmarks.csv");
  return cell;
}

}  // namespace

std::vector<std::string> sample_file_names(const std::vector<fap::LoadedSample>& samples) {
  std::vector<std::string> names;
  std::map<std::string, int> seen;
  for (const auto& s : samples) {
    const std::string base = file_safe(s.sample.subject + "_" + s.sample.expression + "_" +
                                       fs::path(s.sample.image).stem().string());
    const int k = ++seen[base];
    names.push_back(k == 1 ? base : base + "_" + std::to_string(k));
  }
  return names;
}

void check_saved_outputs(const std::string& landmarks_dir, const std::string& overlay_dir,
                         const std::vector<fap::LoadedSample>& samples,
                         const std::vector<std::string>& sets) {
  std::vector<std::string> inputs = sets;
  for (const auto& s : samples) {
    inputs.push_back(s.sample.image);
    if (!s.sample.landmarks.empty()) inputs.push_back(s.sample.landmarks);
    const fs::path beside = fs::path(s.sample.image).replace_extension(".pts");
    inputs.push_back(beside.string());
  }
  const cli::InputFiles files(inputs);
  const auto names = sample_file_names(samples);
  for (const auto& n : names) {
    if (!landmarks_dir.empty()) files.check(landmarks_dir + "/" + n + ".pts");
    if (!overlay_dir.empty()) files.check(overlay_dir + "/" + n + ".jpg");
  }
  if (!landmarks_dir.empty()) files.check(landmarks_dir + "/landmarks.csv");
}

void save_landmarks(const std::string& dir, const std::vector<fap::LoadedSample>& samples) {
  cli::ensure_output_dir(dir);
  const auto names = sample_file_names(samples);
  // The manifest first: a cell it cannot hold stops the run before any file is written.
  std::string manifest = "image,subject,expression,landmarks\n";
  for (size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    if (!s.shape) continue;
    manifest += manifest_cell(fs::absolute(s.sample.image).lexically_normal().string(), "image") +
                "," + manifest_cell(s.sample.subject, "subject") + "," +
                manifest_cell(s.sample.expression, "expression") + "," + names[i] + ".pts\n";
  }
  for (size_t i = 0; i < samples.size(); ++i)
    if (samples[i].shape) shape::write_pts(dir + "/" + names[i] + ".pts", *samples[i].shape);
  write_text_atomically(dir + "/landmarks.csv", manifest);
}

int write_overlays(const std::string& dir, const std::vector<fap::LoadedSample>& samples,
                   const shape::Scheme& scheme, int threads) {
  cli::ensure_output_dir(dir);
  const auto names = sample_file_names(samples);
  std::vector<std::string> errors(samples.size());
  std::vector<char> written(samples.size(), 0);
  parallel_for(int(samples.size()), resolve_threads(threads), [&](int i) {
    const auto& s = samples[i];
    if (!s.shape) return;
    try {
      const cv::Mat photo = read_image(s.sample.image, cv::IMREAD_COLOR);
      cli::write_image(dir + "/" + names[i] + ".jpg", cli::draw_landmarks(photo, *s.shape, scheme));
      written[i] = 1;
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  });
  int n = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!errors[i].empty()) std::cerr << "mien-fap-learn: --overlay: " << errors[i] << "\n";
    n += written[i];
  }
  return n;
}

}  // namespace mien::fap_learn
