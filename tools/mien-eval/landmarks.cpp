// mien-eval landmarks: NME, CED, AUC and failure rate of predicted landmarks against the truth.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../common/cli.hpp"
#include "../common/option_groups.hpp"
#include "../common/plot.hpp"
#include "eval.hpp"
#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/version.hpp"
#include "mien/shape/landmark_evaluation.hpp"
#include "mien/shape/landmark_io.hpp"

namespace cli = mien::cli;
namespace fs = std::filesystem;
namespace po = boost::program_options;
using namespace mien::shape;

namespace {

nlohmann::json summary_json(const ErrorSummary& s) {
  auto num = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  return {{"faces", s.n},
          {"missing", s.missing},
          {"mean", num(s.mean)},
          {"std", num(s.std)},
          {"median", num(s.median)},
          {"mad", num(s.mad)},
          {"max", num(s.max)},
          {"failure_rate_0.08", s.failure_rate_008},
          {"failure_rate_0.10", s.failure_rate_010},
          {"auc_0.08", s.auc_008},
          {"auc_0.10", s.auc_010}};
}

// report.json, per_image.csv, ced.csv and ced.png.
void write_report(const std::string& out, const LandmarkEvaluation& ev, NmeNormalisation norm,
                  const std::string& truth, const std::vector<std::string>& pred,
                  const std::string& label, double ced_max) {
  cli::ensure_output_dir(out);
  const ErrorSummary& s = ev.overall;
  nlohmann::json j;
  j["tool"] = mien::version_line("mien-eval landmarks");
  j["normalisation"] = to_string(norm);
  j["truth"] = truth;
  j["pred"] = pred.size() == 1 ? nlohmann::json(pred.front()) : nlohmann::json(pred);
  j["overall"] = summary_json(s);
  for (const auto& [k, v] : ev.regions) j["regions"][k] = summary_json(v);
  mien::write_text_atomically(out + "/report.json", j.dump(2) + "\n");
  std::ostringstream per;
  per << "image,nme";
  for (const auto& [k, v] : ev.regions) per << ',' << k;
  per << ",note\n" << std::setprecision(6);
  for (const auto& r : ev.faces) {
    per << r.stem << ',' << r.nme;
    for (const auto& [k, v] : r.regions) per << ',' << v;
    per << ",\"" << r.note << "\"\n";
  }
  mien::write_text_atomically(out + "/per_image.csv", per.str());
  std::vector<double> th;
  for (int i = 0; i <= 300; ++i) th.push_back(ced_max * i / 300.0);
  const std::vector<double> ced = ced_curve(ev.errors, th);
  std::ostringstream c;
  c << "nme,fraction\n" << std::setprecision(6);
  for (size_t i = 0; i < th.size(); ++i) c << th[i] << ',' << ced[i] << '\n';
  mien::write_text_atomically(out + "/ced.csv", c.str());
  std::ostringstream title;
  title << "CED, " << s.n << " faces: mean NME " << std::setprecision(4) << s.mean << ", AUC(0.08) "
        << s.auc_008 << ", failures(>0.08) " << s.failure_rate_008;
  cli::PlotSpec spec;
  spec.title = title.str();
  spec.x_label = std::string("NME (normalised by ") + normaliser_description(norm) + ")";
  spec.y_label = "fraction of faces";
  spec.x_max = ced_max;
  cli::write_png(out + "/ced.png", cli::plot_curves({{label, th, ced}}, spec));
}

}  // namespace

int eval_landmarks(int argc, char** argv) {
  cli::Tool tool("mien-eval landmarks",
                 "mien-eval landmarks --truth DIR|LIST --pred DIR [--pred DIR...] [--norm " +
                     mien::enum_choices(kNmeNormalisationNames, "|") + "] [--out DIR]");
  std::vector<std::string> pred;
  std::string truth, norm_name = to_string(NmeNormalisation::kOuterCorners), out,
                     scheme_name = kDefaultScheme, label = "mien ASM";
  double ced_max = 0.15;
  tool.options().add_options()(
      "truth", po::value(&truth),
      "true landmarks: a folder of images with .pts, a list file or an imglab .xml")(
      "pred", po::value(&pred)->composing(),
      "folder of predicted <stem>.pts (repeatable: the folders of a sharded run, merged)")(
      "norm", cli::defaulted(&norm_name),
      "reference distance: corners (outer eye corners), pupils (eye centres) or box (box "
      "diagonal)")("scheme", cli::defaulted(&scheme_name), "landmark scheme")(
      "out,o", po::value(&out), "write report.json, per_image.csv, ced.csv and ced.png here")(
      "label", cli::defaulted(&label), "the curve's name in the CED plot")(
      "ced-max", cli::defaulted(&ced_max), "largest NME on the CED plot's axis");
  return tool.run(argc, argv, [&](const po::variables_map& vm) -> int {
    cli::require(vm, "truth");
    cli::require(vm, "pred");
    if (!(ced_max > 0.0 && ced_max <= 1.0)) throw cli::UsageError("--ced-max must be in (0, 1]");
    const NmeNormalisation norm = nme_normalisation_from_string(norm_name);
    const Scheme scheme = find_scheme(scheme_name);
    const LandmarkEvaluation ev = evaluate_predictions(read_dataset(truth), pred, scheme, norm);
    for (const auto& why : ev.skipped) std::cerr << tool.name() << ": " << why << "\n";
    if (ev.faces.empty()) throw mien::IoError(truth + ": no faces with true landmarks");
    const ErrorSummary& s = ev.overall;
    std::cout << std::fixed << std::setprecision(4) << "faces: " << s.n
              << " (missing predictions: " << s.missing << ")\nNME (" << to_string(norm)
              << "): mean " << s.mean << ", median " << s.median << " (std " << s.std << ", MAD "
              << s.mad << ", max " << s.max << "; over the " << s.n - s.missing
              << " faces with a prediction)\nfailure rate: " << s.failure_rate_008 << " at 0.08, "
              << s.failure_rate_010
              << " at 0.10 (a missing prediction is a failure)\nAUC@0.08: " << s.auc_008
              << " (AUC@0.10 " << s.auc_010 << ")\n";
    for (const auto& [k, v] : ev.regions)
      std::cout << "  " << std::left << std::setw(6) << k << " mean " << v.mean << "\n";
    if (!out.empty()) write_report(out, ev, norm, truth, pred, label, ced_max);
    return ev.skipped.empty() ? cli::kExitOk : cli::kExitSomeFailed;
  });
}
