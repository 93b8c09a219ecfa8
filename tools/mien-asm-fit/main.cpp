// mien-asm-fit: finds the landmarks of faces with a trained ASM (docs/cli.md).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../common/cli.hpp"
#include "../common/draw.hpp"
#include "../common/option_groups.hpp"
#include "../common/plot.hpp"
#include "../common/report_header.hpp"
#include "../common/shard.hpp"
#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/core/parallel.hpp"
#include "mien/core/statistics.hpp"
#include "mien/shape/box_io.hpp"
#include "mien/shape/landmark_io.hpp"
#include "mien/shape/landmarker.hpp"

namespace cli = mien::cli;
namespace fs = std::filesystem;
namespace po = boost::program_options;
using namespace mien::shape;

namespace {

struct ItemResult {
  bool ok = false;
  std::string error;
  double detect_ms = 0.0, fit_ms = 0.0;
  int iterations = 0, faces = 0;  // faces: fitted (more than one with --all-faces or --boxes)
  double profile_cost = std::numeric_limits<double>::quiet_NaN();  // the first face's, if known
  bool second_opinion = false;     // the detector's later passes were searched too
  double rescue_scale = 0.0;       // the rescue start's scale whose fit was kept, 0 none
  std::vector<double> face_costs;  // every fitted face's profile cost, where known
  int rejected = 0;                // detected boxes passed over as no face (--reject-above)
  std::string status;
  std::vector<ImglabBox> fitted;  // each face's start box and points (for --imglab)
};

// Where each image's start boxes come from.
struct StartRule {
  LocateOptions locate;
  bool all_faces = false;  // every detected face, <stem>_<k>.pts
  const std::map<std::string, std::vector<FaceBox>>* boxes = nullptr;  // --boxes
  BoxSource box_convention = BoxSource::kPoints;
  bool numbered = false;  // outputs <stem>_<k>.pts
};

// The fits of one image by the rule; a failure to find a face is thrown.
std::vector<LocateResult> locate_faces(const ListEntry& e, const AsmModel& model,
                                       const StartRule& rule, const cv::Mat& gray,
                                       std::unique_ptr<FaceDetector>& detector, int& rejected) {
  const LocateOptions& lo = rule.locate;
  if (rule.boxes) {
    const auto found = rule.boxes->find(box_key(e.image));
    if (found == rule.boxes->end() || found->second.empty())
      throw mien::IoError(e.image + ": --boxes gives no box for this image");
    std::vector<LocateResult> out;
    for (const FaceBox& b : found->second)
      out.push_back(locate_in_box(model, gray, b, rule.box_convention, lo.fit));
    return out;
  }
  if (!detector) detector = std::make_unique<FaceDetector>(model.detector);
  if (rule.all_faces) {
    std::vector<LocateResult> out = locate_every_face(model, *detector, gray, lo, &rejected);
    if (out.empty() && rejected > 0) {
      throw mien::IoError(e.image + ": no face found (" + std::to_string(rejected) +
                          " detected boxes fitted like no face: profile cost above " +
                          mien::format_number(lo.reject_above) + ", --reject-above)");
    }
    if (out.empty()) throw mien::IoError(e.image + ": no face found");
    return out;
  }
  std::optional<Shape> truth;
  if (lo.start != StartBox::kLargestDetection) truth = load_landmarks(e, model.n_points());
  if (lo.start == StartBox::kTruthBox && !truth)
    throw mien::IoError(e.image + ": --box-from-pts: no .pts beside the image");
  LocateResult located = locate_landmarks(model, *detector, gray, lo, truth);
  if (!located.fit) throw mien::IoError(e.image + ": " + located.failure);
  return {std::move(located)};
}

std::string output_stem(const ListEntry& e, const StartRule& rule, size_t k) {
  return entry_name(e) + (rule.numbered ? "_" + std::to_string(k) : "");
}

// One image: located, written as <stem>.pts or <stem>_<k>.pts (and the overlays); failures are
// kept, not thrown.
ItemResult fit_one(const ListEntry& e, const AsmModel& model, const StartRule& rule,
                   std::unique_ptr<FaceDetector>& detector, const std::string& out, bool overlay) {
  ItemResult r;
  try {
    const cv::Mat colour = mien::read_image(e.image, cv::IMREAD_COLOR);
    cv::Mat gray;
    cv::cvtColor(colour, gray, cv::COLOR_BGR2GRAY);
    const std::vector<LocateResult> faces =
        locate_faces(e, model, rule, gray, detector, r.rejected);
    for (size_t k = 0; k < faces.size(); ++k) {
      const LocateResult& located = faces[k];
      r.detect_ms += located.detect_ms;
      r.fit_ms += located.fit_ms;
      r.iterations += located.fit->iterations;
      r.fitted.push_back({located.box.box, located.fit->shape, false});
      if (k == 0) r.status = to_string(located.fit->status);
      if (k == 0) r.profile_cost = located.fit->profile_cost;
      if (k == 0) r.second_opinion = located.second_opinion;
      if (k == 0) r.rescue_scale = located.rescue_scale;
      if (k == 0 && located.rejected > 0) r.rejected = located.rejected;
      if (std::isfinite(located.fit->profile_cost))
        r.face_costs.push_back(located.fit->profile_cost);
      const std::string stem = output_stem(e, rule, k);
      write_pts(out + "/" + stem + ".pts", located.fit->shape);
      if (overlay) {
        cli::write_png(out + "/" + stem + "_overlay.png",
                       cli::draw_landmarks(colour, located.fit->shape, model.scheme));
      }
    }
    r.faces = int(faces.size());
    r.ok = true;
  } catch (const std::exception& ex) {
    r.error = ex.what();
  }
  return r;
}

// Before any work: no prediction may land on an input (the image, its landmarks, or the .pts
// beside it, which the evaluation reads), nor the report; two inputs may not share a stem (their
// predictions would be one file). Numbered outputs (<stem>_<k>.pts) may not land on an input
// either, whatever k.
void check_outputs(const std::string& out, const std::string& report,
                   const std::vector<ListEntry>& entries, const std::vector<std::string>& others,
                   bool numbered) {
  std::vector<std::string> inputs = others, names;
  std::map<std::string, std::string> image_of;  // output name -> its image
  for (const auto& e : entries) {
    const std::string beside = fs::path(e.image).replace_extension(".pts").string();
    inputs.insert(inputs.end(), {e.image, e.landmarks, beside});
    const auto [it, fresh] = image_of.emplace(entry_name(e), e.image);
    if (!fresh) {
      throw cli::UsageError("inputs " + it->second + " and " + e.image + " share the name '" +
                            it->first + "': their predictions would be one file");
    }
    names.push_back(entry_name(e));
  }
  const cli::InputFiles files(inputs);
  if (!report.empty()) files.check(report);
  if (!numbered) {
    for (const auto& name : names) files.check(out + "/" + name + ".pts");
    return;
  }
  std::error_code ec;
  for (const auto& input : inputs) {
    if (input.empty() ||
        !fs::equivalent(
            fs::path(input).parent_path().empty() ? fs::path(".") : fs::path(input).parent_path(),
            out, ec))
      continue;
    const std::string name = fs::path(input).filename().string();
    for (const auto& entry_stem : names) {
      const std::string stem = entry_stem + "_";
      if (name.size() > stem.size() + 4 && name.compare(0, stem.size(), stem) == 0 &&
          name.compare(name.size() - 4, 4, ".pts") == 0 &&
          name.find_first_not_of("0123456789", stem.size()) == name.size() - 4)
        throw cli::UsageError("the prediction " + out + "/" + name + " would replace the input " +
                              input);
    }
  }
}

// Prints every failure and the counts and mean and median times (a few hard faces, which the
// rescue and the second opinions fit several times, pull the mean above the typical face's);
// returns the number of failures.
int print_summary(const std::string& tool, const std::vector<ItemResult>& results,
                  const std::string& out, bool detected_faces) {
  int failed = 0, fitted = 0, faces = 0;
  std::vector<double> fit_ms, detect_ms;
  for (const ItemResult& r : results) {
    if (!r.ok) {
      ++failed;
      std::cerr << tool << ": " << r.error << "\n";
      continue;
    }
    ++fitted;
    faces += r.faces;
    fit_ms.push_back(r.fit_ms / r.faces);
    if (detected_faces) detect_ms.push_back(r.detect_ms);
  }
  const auto mean = [](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
  };
  std::cout << "fitted " << fitted << " of " << results.size() << " images into " << out;
  if (faces != fitted) std::cout << " (" << faces << " faces)";
  if (fitted > 0)
    std::cout << "; fit " << mean(fit_ms) << " ms a face on average (median "
              << mien::median(fit_ms) << ")";
  if (!detect_ms.empty())
    std::cout << ", detection " << mean(detect_ms) << " ms (median " << mien::median(detect_ms)
              << ")";
  std::cout << "\n";
  if (failed > 0) std::cout << "failed: " << failed << "\n";
  return failed;
}

// Every fitted face as an imglab dataset: the box it started from and its points; image paths
// relative to the XML's folder.
void write_predictions_xml(const std::string& path, const std::vector<ListEntry>& entries,
                           const std::vector<ItemResult>& results) {
  const fs::path base = fs::absolute(fs::path(path)).parent_path();
  std::vector<ImglabImage> images;
  std::map<std::string, size_t> index;  // the faces of one image (imglab entries) go together
  for (size_t i = 0; i < entries.size(); ++i) {
    if (!results[i].ok) continue;
    const std::string file =
        fs::absolute(entries[i].image).lexically_normal().lexically_relative(base).string();
    const auto [it, fresh] = index.emplace(file, images.size());
    if (fresh) images.push_back({file, {}});
    auto& boxes = images[it->second].boxes;
    boxes.insert(boxes.end(), results[i].fitted.begin(), results[i].fitted.end());
  }
  write_imglab(path, images, "mien-asm-fit predictions");
}

void write_report(const std::string& path, const std::vector<ListEntry>& entries,
                  const std::vector<ItemResult>& results, nlohmann::json run) {
  nlohmann::json images = nlohmann::json::array();
  for (size_t i = 0; i < entries.size(); ++i) {
    const ItemResult& r = results[i];
    images.push_back({{"image", entries[i].image},
                      {"name", entry_name(entries[i])},
                      {"ok", r.ok},
                      {"error", r.error},
                      {"status", r.status},
                      {"iterations", r.iterations},
                      {"faces", r.faces},
                      {"detect_ms", r.detect_ms},
                      {"fit_ms", r.fit_ms}});
    if (std::isfinite(r.profile_cost)) images.back()["profile_cost"] = r.profile_cost;
    if (r.second_opinion) images.back()["second_opinion"] = true;
    if (r.rescue_scale > 0) images.back()["rescue_scale"] = r.rescue_scale;
    if (r.face_costs.size() > 1) images.back()["face_costs"] = r.face_costs;
    if (r.rejected > 0) images.back()["rejected"] = r.rejected;
  }
  const nlohmann::json j = {{"run", std::move(run)}, {"images", std::move(images)}};
  mien::write_text_atomically(path, j.dump(2) + "\n");
}

}  // namespace

int main(int argc, char** argv) {
  cli::Tool tool("mien-asm-fit",
                 "mien-asm-fit [--model MODEL.yml] --out DIR (IMAGE... | --list LIST) [options]");
  cli::FitOptionGroup fit_group;
  std::string model_path = cli::default_asm_model(), out, list, report_path, shard_text = "1/1";
  double second_opinion = LocateOptions{}.second_opinion_above;
  double reject_above = LocateOptions{}.reject_above;
  std::string boxes_path, box_convention = "points", imglab_path;
  std::vector<std::string> images;
  bool overlay = false, box_from_pts = false, match_truth = false, all_faces = false;
  double variance = 0.0;
  tool.options().add_options()("model,m", cli::defaulted(&model_path), "the ASM model")(
      "out,o", po::value(&out), "output folder: <stem>.pts per fitted image")(
      "image", po::value(&images)->composing(), "images to fit (also as positional arguments)")(
      "list", po::value(&list), "a list file (or folder, or imglab .xml) of images to fit")(
      "overlay", po::bool_switch(&overlay), "also write <stem>_overlay.png with the points drawn")(
      "box-from-pts", po::bool_switch(&box_from_pts),
      "start from the bounding box of each image's .pts instead of the detector (search alone)")(
      "match-truth", po::bool_switch(&match_truth),
      "evaluation protocol: of the detected faces, fit the one that matches the image's .pts (else "
      "the largest)")("all-faces", po::bool_switch(&all_faces),
                      "fit every detected face, not only the largest: <stem>_<k>.pts, k = 0, 1, "
                      "... largest first")(
      "boxes", po::value(&boxes_path),
      "start from the boxes of this file instead of the detector (a user's detector: lines "
      "'IMAGE X Y W H [ROLL]', or an imglab .xml; docs/formats.md); an image with more than one "
      "box gives <stem>_<k>.pts for all")(
      "imglab", po::value(&imglab_path),
      "also write every fitted face (its start box and points) into this imglab .xml")(
      "box-convention", cli::defaulted(&box_convention),
      "what the --boxes are: points (tight boxes around the landmarks, the 300-W ground-truth "
      "boxes) or detector (boxes like this model's Haar detector's)")(
      "report", po::value(&report_path), "write per-image status and timings as JSON here")(
      "second-opinion-above", cli::defaulted(&second_opinion),
      "from the detector: where the fit's profile cost is above this, also search the "
      "detector's later passes (fallback cascade, turned) and keep the fit that costs less (0: "
      "never)")("reject-above", cli::defaulted(&reject_above),
                "from the detector: a fit whose profile cost is above this looks like no face (a "
                "false detection): the next box is fitted instead (with --all-faces: dropped; "
                "0: never)")(
      "variance", cli::defaulted(&variance),
      "keep only the model's first shape modes, those that hold this share of the variance (as "
      "if trained with --variance; 0: all the model keeps)")(
      "shard", cli::defaulted(&shard_text),
      "fit part K of N of the images only (K/N, by the digest of each file stem: the parts' "
      "outputs together are one run's; docs/cli.md, \"Batches on a cluster\")");
  cli::add_fit_options(tool.options(), fit_group);
  tool.positional().add("image", -1);
  return tool.run(argc, argv, [&](const po::variables_map& vm) -> int {
    cli::require(vm, "out");
    if (images.empty() && list.empty()) throw cli::UsageError("give images or --list");
    if (!images.empty() && !list.empty()) throw cli::UsageError("give images or --list, not both");
    if (int(box_from_pts) + int(match_truth) + int(all_faces) + int(!boxes_path.empty()) > 1)
      throw cli::UsageError("give one of --box-from-pts, --match-truth, --all-faces and --boxes");
    StartRule rule;
    LocateOptions& lo = rule.locate;
    lo.fit = fit_group.resolve();
    if (!(second_opinion >= 0.0 && second_opinion <= 1e6))
      throw cli::UsageError("--second-opinion-above must be in 0..1e6");
    lo.second_opinion_above = second_opinion;
    if (!(reject_above >= 0.0 && reject_above <= 1e6))
      throw cli::UsageError("--reject-above must be in 0..1e6");
    lo.reject_above = reject_above;
    lo.start = box_from_pts  ? StartBox::kTruthBox
               : match_truth ? StartBox::kMatchingDetection
                             : StartBox::kLargestDetection;
    if (box_convention != "points" && box_convention != "detector")
      throw cli::UsageError("--box-convention must be points or detector, got '" + box_convention +
                            "'");
    rule.box_convention = box_convention == "points" ? BoxSource::kPoints : BoxSource::kDetector;
    rule.all_faces = all_faces;
    std::map<std::string, std::vector<FaceBox>> boxes;
    if (!boxes_path.empty()) {
      boxes = read_boxes(boxes_path);
      rule.boxes = &boxes;
      for (const auto& [image, list] : boxes) rule.numbered |= list.size() > 1;
    }
    rule.numbered |= all_faces;
    std::vector<ListEntry> entries;
    if (!list.empty()) {
      entries = read_dataset(list);
    } else {
      for (const auto& i : images) entries.push_back({i, "", std::nullopt, ""});
    }
    const cli::Shard shard = cli::parse_shard(shard_text);
    AsmModel model = load_model(model_path);
    if (variance != 0.0) {
      if (!(variance > 0.0 && variance <= 1.0))
        throw cli::UsageError("--variance must be in (0, 1] (or 0: the model's own)");
      model.shape_model = mien::shape::keep_variance(model.shape_model, variance);
    }
    check_outputs(out, report_path, entries, {model_path, boxes_path}, rule.numbered);
    if (!imglab_path.empty()) {
      cli::check_not_input(imglab_path, {model_path, boxes_path, list});
      for (const auto& e : entries) cli::check_not_input(imglab_path, {e.image, e.landmarks});
      cli::check_output_file(imglab_path);
    }
    {  // after the checks, which see every input whatever the part
      std::vector<std::string> paths;
      for (const auto& e : entries) paths.push_back(e.image);
      std::vector<ListEntry> part;
      for (size_t i : cli::shard_indices(shard, paths)) part.push_back(entries[i]);
      entries = std::move(part);
    }
    cli::ensure_output_dir(out);
    const int threads = mien::resolve_threads(tool.common().threads);
    std::vector<std::unique_ptr<FaceDetector>> detectors(threads);
    std::vector<ItemResult> results(entries.size());
    cli::Progress progress(tool.name(), tool.common().quiet);
    mien::parallel_for_progress(
        int(entries.size()), threads, "fitting", std::ref(progress), [&](int i, int w) {
          results[i] = fit_one(entries[i], model, rule, detectors[w], out, overlay);
        });
    const int failed =
        print_summary(tool.name(), results, out, !box_from_pts && boxes_path.empty());
    if (!report_path.empty())
      write_report(
          report_path, entries, results,
          cli::report_header(tool.name(), vm, {"model", "list", "boxes", "config"}, {"image"}));
    if (!imglab_path.empty()) write_predictions_xml(imglab_path, entries, results);
    return failed > 0 ? cli::kExitSomeFailed : cli::kExitOk;
  });
}
