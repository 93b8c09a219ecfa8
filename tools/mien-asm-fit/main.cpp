// mien-asm-fit: finds the landmarks of faces with a trained ASM (docs/cli.md).
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../common/cli.hpp"
#include "../common/draw.hpp"
#include "../common/plot.hpp"
#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/core/parallel.hpp"
#include "mien/shape/fit.hpp"
#include "mien/shape/landmark_io.hpp"

namespace cli = mien::cli;
namespace fs = std::filesystem;
namespace po = boost::program_options;
using namespace mien::shape;

namespace {

struct ItemResult {
  bool ok = false;
  std::string error;
  double detect_ms = 0.0, fit_ms = 0.0;
  int iterations = 0;
  std::string status;
};

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string tool = "mien-asm-fit";
  const std::string usage =
      tool + " [--model MODEL.yml] --out DIR (IMAGE... | --list LIST) [options]";
  cli::CommonOptions common;
  FitOptions fo;
  std::string model_path = cli::default_asm_model(), out, list, method = "robust",
              bound = "three-sigma", report_path;
  std::vector<std::string> images;
  bool overlay = false, box_from_pts = false, match_truth = false;
  po::options_description desc("Options");
  desc.add_options()("model,m", po::value(&model_path)->default_value(model_path), "the ASM model")(
      "out,o", po::value(&out), "output folder: <stem>.pts per fitted image")(
      "image", po::value(&images)->composing(), "images to fit (also as positional arguments)")(
      "list", po::value(&list), "a list file (or folder, or imglab .xml) of images to fit")(
      "overlay", po::bool_switch(&overlay), "also write <stem>_overlay.png with the points drawn")(
      "box-from-pts", po::bool_switch(&box_from_pts),
      "start from the bounding box of each image's .pts instead of the detector (search alone)")(
      "match-truth", po::bool_switch(&match_truth),
      "evaluation protocol: of the detected faces, fit the one that matches the image's .pts (else "
      "the largest)")("method", po::value(&method)->default_value(method),
                      "shape fit: robust (Ceres, Huber, bounded) or classic")(
      "bound", po::value(&bound)->default_value(bound),
      "shape parameter bound: three-sigma (|b|<=3 sqrt(l)), paper (|b|<=sqrt(3) l) or none")(
      "max-iterations", po::value(&fo.max_iterations)->default_value(fo.max_iterations),
      "per pyramid level")("tolerance", po::value(&fo.tolerance_px)->default_value(fo.tolerance_px),
                           "convergence: mean move in level pixels")(
      "huber", po::value(&fo.huber_px)->default_value(fo.huber_px),
      "Huber scale of the robust fit (level pixels)")(
      "prior", po::value(&fo.prior_px)->default_value(fo.prior_px),
      "robust fit: Gaussian shape prior, as the point noise in level pixels at which it weighs as "
      "much as the image (0: bounds only, the paper's)")(
      "search-half-length", po::value(&fo.search_half_length)->default_value(0),
      "search offsets -m..m (0: the model's)")("report", po::value(&report_path),
                                               "write per-image status and timings as JSON here");
  cli::add_common_options(desc, common);
  po::positional_options_description pos;
  pos.add("image", -1);
  return cli::run(
      tool,
      [&]() -> int {
        po::variables_map vm;
        if (!cli::parse(argc, argv, desc, &pos, vm, usage, common)) return cli::kExitOk;
        if (out.empty()) throw cli::UsageError("--out is required");
        if (images.empty() && list.empty()) throw cli::UsageError("give images or --list");
        if (!images.empty() && !list.empty())
          throw cli::UsageError("give images or --list, not both");
        fo.method = shape_fit_method_from_string(method);
        fo.bound = bound_rule_from_string(bound);
        fo.validate();
        std::vector<ListEntry> entries;
        if (!list.empty()) {
          entries = read_dataset(list);
        } else {
          for (const auto& i : images) entries.push_back({i, "", std::nullopt});
        }
        const AsmModel model = load_model(model_path);
        cli::ensure_output_dir(out);
        for (const auto& e : entries) {
          const std::string stem = file_stem(e.image);
          cli::check_not_input(out + "/" + stem + ".pts", {e.image, e.landmarks, model_path});
        }
        const int threads = mien::resolve_threads(common.threads);
        std::vector<std::unique_ptr<FaceDetector>> detectors(threads);
        std::vector<ItemResult> results(entries.size());
        cli::Progress progress(tool, common.quiet);
        mien::parallel_for_progress(
            int(entries.size()), threads, "fitting", std::ref(progress), [&](int i, int w) {
              ItemResult& r = results[i];
              const ListEntry& e = entries[i];
              try {
                const cv::Mat colour = mien::read_image(e.image, cv::IMREAD_COLOR);
                cv::Mat gray;
                cv::cvtColor(colour, gray, cv::COLOR_BGR2GRAY);
                cv::Rect2d box;
                BoxSource source = BoxSource::kDetector;
                if (box_from_pts) {
                  const auto truth = load_landmarks(e, model.n_points());
                  if (!truth)
                    throw mien::IoError(e.image + ": --box-from-pts: no .pts beside the image");
                  box = points_box(*truth);
                  source = BoxSource::kPoints;
                } else {
                  if (!detectors[w]) detectors[w] = std::make_unique<FaceDetector>(model.detector);
                  const auto t0 = std::chrono::steady_clock::now();
                  const auto faces = detectors[w]->detect(gray);
                  r.detect_ms = ms_since(t0);
                  if (faces.empty()) throw mien::IoError(e.image + ": no face found");
                  box = faces.front();
                  if (match_truth) {
                    const auto truth = load_landmarks(e, model.n_points());
                    const int k = truth ? match_detection(faces, *truth) : -1;
                    if (truth && k < 0) {
                      throw mien::IoError(e.image + ": no detected face matches its .pts");
                    }
                    if (k >= 0) box = faces[k];
                  }
                }
                const auto t1 = std::chrono::steady_clock::now();
                const FitResult fit_result =
                    fit(model, gray, initial_shape(model, box, source), fo);
                r.fit_ms = ms_since(t1);
                r.iterations = fit_result.iterations;
                r.status = to_string(fit_result.status);
                const std::string stem = file_stem(e.image);
                write_pts(out + "/" + stem + ".pts", fit_result.shape);
                if (overlay) {
                  cli::write_png(out + "/" + stem + "_overlay.png",
                                 cli::draw_landmarks(colour, fit_result.shape, model.scheme));
                }
                r.ok = true;
              } catch (const std::exception& ex) {
                r.error = ex.what();
              }
            });
        int failed = 0;
        double det = 0, fitms = 0;
        int fitted = 0, detected = 0;
        for (size_t i = 0; i < entries.size(); ++i) {
          const ItemResult& r = results[i];
          if (!r.ok) {
            ++failed;
            std::cerr << tool << ": " << r.error << "\n";
            continue;
          }
          ++fitted;
          fitms += r.fit_ms;
          if (!box_from_pts) ++detected, det += r.detect_ms;
        }
        std::cout << "fitted " << fitted << " of " << entries.size() << " images into " << out;
        if (fitted > 0) std::cout << "; mean fit " << fitms / fitted << " ms";
        if (detected > 0) std::cout << ", mean detection " << det / detected << " ms";
        std::cout << "\n";
        if (failed > 0) std::cout << "failed: " << failed << "\n";
        if (!report_path.empty()) {
          nlohmann::json j = nlohmann::json::array();
          for (size_t i = 0; i < entries.size(); ++i) {
            const ItemResult& r = results[i];
            j.push_back({{"image", entries[i].image},
                         {"ok", r.ok},
                         {"error", r.error},
                         {"status", r.status},
                         {"iterations", r.iterations},
                         {"detect_ms", r.detect_ms},
                         {"fit_ms", r.fit_ms}});
          }
          mien::write_text_atomically(report_path, j.dump(2) + "\n");
        }
        return failed > 0 ? cli::kExitSomeFailed : cli::kExitOk;
      },
      &desc, usage);
}
