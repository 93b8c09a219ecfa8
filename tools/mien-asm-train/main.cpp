// mien-asm-train: trains the 68-point ASM from images with landmarks (docs/cli.md).
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../common/cli.hpp"
#include "../common/option_groups.hpp"
#include "../common/report_header.hpp"
#include "../common/shard.hpp"
#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/shape/train.hpp"
#include "mien/shape/train_part.hpp"

namespace cli = mien::cli;
namespace po = boost::program_options;
using namespace mien::shape;

namespace {

// Every --data set's entries, in order; `inputs` gains every image and landmark file.
std::vector<ListEntry> read_training_sets(const std::vector<std::string>& data,
                                          std::vector<std::string>& inputs) {
  std::vector<ListEntry> entries;
  for (const auto& d : data) {
    auto part = read_dataset(d);
    for (const auto& e : part) {
      inputs.push_back(e.image);
      if (!e.landmarks.empty()) inputs.push_back(e.landmarks);
    }
    entries.insert(entries.end(), part.begin(), part.end());
  }
  return entries;
}

void print_result(const std::string& out, const TrainResult& result, const TrainOptions& opt) {
  const TrainReport& rep = result.report;
  const ShapeModel& sm = result.model.shape_model;
  std::cout << "model: " << out << "\n"
            << "images: " << rep.n_listed << " listed, " << rep.n_used << " used, "
            << rep.skipped.size() << " skipped" << (opt.mirror ? " (x2 mirrored)" : "") << "\n"
            << "shape modes: " << sm.n_modes() << " keeping " << 100.0 * sm.variance_explained()
            << "% of the variance (asked " << 100.0 * opt.shape.variance_kept << "%)\n"
            << "procrustes: " << rep.procrustes_iterations << " iterations, "
            << (rep.procrustes_converged ? "converged" : "NOT converged") << "\n"
            << "detector: matched " << result.model.detector_box.n_samples << " of " << rep.n_used
            << " faces (box mapping RMS " << result.model.detector_box.rms_error
            << " box widths); missed " << rep.detector_missed.size() << "\n";
  if (!result.model.detector.fallback_cascade.empty()) {
    std::cout << "fallback cascade alone: matched " << result.model.fallback_box.n_samples << " of "
              << rep.n_used << " faces (box mapping RMS " << result.model.fallback_box.rms_error
              << " box widths)\n";
  }
  std::cout << "time: " << rep.seconds << " s\n";
  for (const auto& s : rep.skipped) std::cout << "skipped: " << s.image << ": " << s.reason << "\n";
}

void write_report(const std::string& path, const std::string& out, const TrainResult& result,
                  nlohmann::json run) {
  const TrainReport& rep = result.report;
  const ShapeModel& sm = result.model.shape_model;
  nlohmann::json j;
  j["run"] = std::move(run);
  j["model"] = out;
  j["listed"] = rep.n_listed;
  j["used"] = rep.n_used;
  j["modes"] = sm.n_modes();
  j["variance_explained"] = sm.variance_explained();
  j["detector_matched"] = result.model.detector_box.n_samples;
  j["detector_missed"] = rep.detector_missed;
  j["seconds"] = rep.seconds;
  j["skipped"] = nlohmann::json::array();
  for (const auto& s : rep.skipped)
    j["skipped"].push_back({{"image", s.image}, {"reason", s.reason}});
  mien::write_text_atomically(path, j.dump(2) + "\n");
}

std::string cell_list(const std::vector<int>& cells) {
  std::string s;
  for (int c : cells) s += (s.empty() ? "" : ",") + std::to_string(c);
  return s;
}

// "16,12,8": whole numbers for `option`; their range is CascadeOptions::validate's.
std::vector<int> parse_cells(const std::string& text, const std::string& option) {
  std::vector<int> cells;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size())
      throw cli::UsageError(option + " " + text + ": give whole numbers, e.g. 16,12,8,8");
    cells.push_back(v);
  }
  if (cells.empty()) throw cli::UsageError(option + ": give at least one number");
  return cells;
}

// --shard K/N: samples the part's images and writes the part file; exit 3 if the part skipped
// images (the merge reports them again).
int write_part(const std::string& out, const std::vector<ListEntry>& entries,
               const cli::Shard& shard, const Scheme& scheme, const TrainOptions& opt,
               cli::Progress& progress) {
  std::vector<std::string> images;
  for (const auto& e : entries) images.push_back(e.image);
  const TrainingPart part = collect_part(entries, cli::shard_indices(shard, images), shard.k,
                                         shard.n, scheme, opt, std::ref(progress));
  save_training_part(out, part);
  const TrainingSamples& s = part.samples;
  std::cout << "part: " << out << " (" << shard.k << "/" << shard.n << ")\n"
            << "images: " << s.n_listed << " of the " << part.n_listed << " listed, "
            << s.used.size() << " used, " << s.skipped.size() << " skipped\n";
  for (const auto& k : s.skipped) std::cout << "skipped: " << k.image << ": " << k.reason << "\n";
  return s.skipped.empty() ? cli::kExitOk : cli::kExitSomeFailed;
}

// --merge PART ...: the samples of the whole list, from its parts.
TrainingSamples merge_part_files(const std::vector<std::string>& files, const Scheme& scheme,
                                 const TrainOptions& opt) {
  std::vector<TrainingPart> parts;
  for (const auto& f : files) parts.push_back(load_training_part(f));
  return merge_parts(parts, files, scheme, opt);
}

}  // namespace

int main(int argc, char** argv) {
  cli::Tool tool("mien-asm-train",
                 "mien-asm-train --data DIR|LIST|XML [--data ...] --out MODEL.yml [options]\n"
                 "       mien-asm-train --data ... --shard K/N --out PART.yml [options]\n"
                 "       mien-asm-train --merge PART.yml [--merge ...] --out MODEL.yml [options]");
  TrainOptions opt;
  // New models search a second cascade where the first finds nothing (the library's default is
  // none, so that older models read and detect as they were trained).
  opt.detector.fallback_cascade = "haarcascade_frontalface_default.xml";
  std::vector<std::string> data, merge;
  bool no_upright = false;
  std::string cascade_cells = cell_list(opt.cascade.cell_px),
              cascade_grid = cell_list(opt.cascade.grid);
  std::string shard_text, out, scheme_name = kDefaultScheme, report_path,
                               descriptor_kind = to_string(opt.profile.kind);
  tool.options().add_options()(
      "data", po::value(&data)->composing(),
      "training images: a folder of images with same-stem .pts, a list file, or an "
      "imglab .xml (repeatable)")("out,o", po::value(&out), "the model file to write (.yml)")(
      "scheme", cli::defaulted(&scheme_name), "landmark scheme: a shipped name or a .yml path")(
      "variance", cli::defaulted(&opt.shape.variance_kept),
      "shape variance the PCA keeps (the paper: 0.98)")(
      "max-modes", cli::defaulted(&opt.shape.max_modes), "cap on shape modes (0: none)")(
      "profile", cli::defaulted(&descriptor_kind),
      ("the descriptor the search matches (" + mien::enum_choices(kDescriptorKindNames) +
       "): hog, orientation histograms; patch, 2D gradient patches; normal, the paper's 1D "
       "profiles along the contour normals")
          .c_str())("levels", cli::defaulted(&opt.profile.levels), "image pyramid levels")(
      "profile-half-length", cli::defaulted(&opt.profile.half_length),
      "k: the descriptor's half size (normal: 2k+1 samples; hog: 4x4 cells of k/2 px)")(
      "search-half-length", cli::defaulted(&opt.profile.search_half_length),
      "m: the search tries offsets -m..m (along each normal, or in x and y)")(
      "face-size", cli::defaulted(&opt.profile.face_rms_px),
      "working resolution: RMS radius of the face in pixels")(
      "regularisation", cli::defaulted(&opt.profile.regularisation),
      "profile covariance ridge, times the mean variance")(
      "mirror", po::bool_switch(&opt.mirror), "also train on every image flipped left-right")(
      "no-upright", po::bool_switch(&no_upright),
      "sample the descriptors unrotated (default: in a frame where the eye line is level)")(
      "cascade", cli::defaulted(&opt.detector.cascade),
      "Haar cascade of the face detector (name in the opencv-data folder, or a path)")(
      "detector-side", cli::defaulted(&opt.detector.max_side_px),
      "the detector searches a copy of the photo whose longer side is at most this (pixels)")(
      "detector-scale-step", cli::defaulted(&opt.detector.scale_factor),
      "the detector's ratio between one window size and the next (OpenCV's scaleFactor)")(
      "detector-neighbours", cli::defaulted(&opt.detector.min_neighbors),
      "windows a face needs to be kept (OpenCV's minNeighbors)")(
      "detector-min-face", cli::defaulted(&opt.detector.min_size_px),
      "smallest face the detector's passes look for, in pixels of that copy")(
      "detector-small-face", cli::defaulted(&opt.detector.small_min_size_px),
      "where no pass finds a face, search that copy once more for faces down to this size "
      "(pixels; 0: not)")(
      "detector-border", cli::defaulted(&opt.detector.border),
      "share of each side added around that copy (edge replicated) so that faces cut by the "
      "frame are found")(
      "detector-roll", cli::defaulted(&opt.detector.roll_deg),
      "when no face is found upright, search again turned by +- this many degrees (0: not)")(
      "detector-fallback", cli::defaulted(&opt.detector.fallback_cascade),
      "a second Haar cascade searched when the first finds no face (as it is and padded, before "
      "the turned passes), with its own box mapping ('': none)")(
      "report", po::value(&report_path), "also write the training report as JSON here")(
      "cascade-stages", cli::defaulted(&opt.cascade.stages),
      "supervised descent stages learned after the profile models (0: none; Xiong and De la "
      "Torre 2013)")("cascade-face-size", cli::defaulted(&opt.cascade.face_rms_px),
                     "the cascade's working resolution: RMS radius of the face in pixels")(
      "cascade-cells", cli::defaulted(&cascade_cells),
      "HOG cell sizes of the cascade's stages in working pixels, coarse to fine "
      "(comma-separated; the last repeats)")(
      "cascade-grid", cli::defaulted(&cascade_grid),
      "cells per side of each stage's HOG grid around a point, 2 (32 features) to 4 (SIFT's 128); "
      "comma-separated, the last repeats")("cascade-starts", cli::defaulted(&opt.cascade.starts),
                                           "perturbed starts per training face for the cascade")(
      "cascade-local-stages", cli::defaulted(&opt.cascade.local_stages),
      "the last this many of the stages move each point by the features around it alone (one map "
      "per point, its moves not projected onto the shape model) instead of the whole shape by "
      "every point's")(
      "cascade-local-reach", cli::defaulted(&opt.cascade.local_reach),
      "the points before and after each point whose cells a local stage also reads")(
      "cascade-affine-copies", cli::defaulted(&opt.cascade.affine_copies),
      "the cascade also learns from this many affine copies of every face (stretched and "
      "sheared beyond the similarity the working frame takes out)")(
      "cascade-affine-jitter", cli::defaulted(&opt.cascade.affine_jitter),
      "those copies' stretch (log) and shear sigma")(
      "cascade-regularisation", cli::defaulted(&opt.cascade.regularisation),
      "ridge weight of the cascade's regression, times the mean feature variance")(
      "cascade-jitter-shift", cli::defaulted(&opt.cascade.jitter_shift),
      "perturbed starts: translation sigma, times the face's box width")(
      "cascade-jitter-scale", cli::defaulted(&opt.cascade.jitter_scale),
      "perturbed starts: log-scale sigma")("cascade-jitter-roll",
                                           cli::defaulted(&opt.cascade.jitter_roll),
                                           "perturbed starts: rotation sigma, radians")(
      "shard", po::value(&shard_text),
      "K/N: sample only part K of N of the images and write that part's statistics to --out "
      "(a training part, not a model); --merge makes the model")(
      "merge", po::value(&merge)->composing()->multitoken(),
      "training parts written with --shard (all N, in any order; repeatable): make the model from "
      "them, byte for byte the model of one run; give the options the parts were made with");
  return tool.run(argc, argv, [&](const po::variables_map& vm) -> int {
    if (merge.empty()) cli::require(vm, "data");
    cli::require(vm, "out");
    if (!merge.empty() && (!data.empty() || !shard_text.empty()))
      throw cli::UsageError("--merge makes the model from parts: give it no --data or --shard");
    if ((!shard_text.empty() || !merge.empty()) && opt.cascade.stages > 0)
      throw cli::UsageError(
          "--cascade-stages trains on every image at once: it cannot be sharded or merged");
    if (!shard_text.empty() && !report_path.empty())
      throw cli::UsageError("--report is written by the merge, not by a --shard part");
    opt.cascade.cell_px = parse_cells(cascade_cells, "--cascade-cells");
    opt.cascade.grid = parse_cells(cascade_grid, "--cascade-grid");
    opt.threads = tool.common().threads;
    opt.profile.kind = descriptor_kind_from_string(descriptor_kind);
    opt.profile.upright = !no_upright;
    opt.producer = cli::version_string(tool.name());
    opt.validate();
    const Scheme scheme = find_scheme(scheme_name);
    std::vector<std::string> inputs = merge.empty() ? data : merge;
    const std::vector<ListEntry> entries = read_training_sets(data, inputs);
    cli::check_not_input(out, inputs);
    cli::check_output_file(out);
    if (!report_path.empty()) {
      cli::check_not_input(report_path, inputs);
      cli::check_output_file(report_path);
    }
    if (merge.empty() && entries.empty()) throw mien::IoError(data.front() + ": no images found");
    cli::Progress progress(tool.name(), tool.common().quiet);
    if (!shard_text.empty())
      return write_part(out, entries, cli::parse_shard(shard_text), scheme, opt, progress);
    TrainResult result;
    if (merge.empty()) {
      result = train(entries, scheme, opt, std::ref(progress));
    } else {
      const auto start = std::chrono::steady_clock::now();
      result =
          train_from_samples(merge_part_files(merge, scheme, opt), scheme, opt, std::ref(progress));
      result.report.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    save_model(out, result.model);
    print_result(out, result, opt);
    if (!report_path.empty())
      write_report(report_path, out, result,
                   cli::report_header(tool.name(), vm, {"data", "merge", "config"}));
    // A batch that skipped images finished, but not with all of them (docs/cli.md, exit 3).
    return result.report.skipped.empty() ? cli::kExitOk : cli::kExitSomeFailed;
  });
}
