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
#include "../common/report_header.hpp"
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

std::string threshold_name(double t) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(4) << t;
  std::string s = o.str();
  while (s.size() > 4 && s.back() == '0')
    s.pop_back();  // 0.08 -> "0.08", 0.1 -> "0.10", 0.035 -> "0.035"
  return s;
}

nlohmann::json summary_json(const ErrorSummary& s) {
  auto num = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  nlohmann::json j = {{"faces", s.n},      {"missing", s.missing},    {"mean", num(s.mean)},
                      {"std", num(s.std)}, {"median", num(s.median)}, {"mad", num(s.mad)},
                      {"max", num(s.max)}};
  for (const auto& t : s.at) {
    j["failure_rate_" + threshold_name(t.threshold)] = t.failure_rate;
    j["auc_" + threshold_name(t.threshold)] = t.auc;
  }
  return j;
}

std::string number_or_empty(double v) {
  std::ostringstream o;
  if (std::isfinite(v)) o << std::setprecision(6) << v;
  return o.str();
}

// One CSV row of a summary, and its header.
std::string summary_header(const ErrorSummary& s) {
  std::string h = "faces,missing,mean,std,median,mad,max";
  for (const auto& t : s.at)
    h += ",failure_rate_" + threshold_name(t.threshold) + ",auc_" + threshold_name(t.threshold);
  return h;
}
std::string summary_row(const ErrorSummary& s) {
  std::ostringstream o;
  o << s.n << ',' << s.missing;
  for (double v : {s.mean, s.std, s.median, s.mad, s.max}) o << ',' << number_or_empty(v);
  for (const auto& t : s.at)
    o << ',' << number_or_empty(t.failure_rate) << ',' << number_or_empty(t.auc);
  return o.str();
}

// report.json, summary.csv, per_image.csv, per_point.csv, ced.csv and ced.png / ced.svg.
void write_report(const std::string& out, const LandmarkEvaluation& ev,
                  const EvaluationOptions& options, nlohmann::json run, const std::string& label,
                  double ced_max) {
  cli::ensure_output_dir(out);
  const ErrorSummary& s = ev.overall;
  nlohmann::json j;
  j["run"] = std::move(run);
  j["normalisation"] = to_string(options.norm);
  j["points"] = options.subset.empty() ? "all" : options.subset;
  j["n_points_evaluated"] = ev.evaluated.size();
  j["missing_faces"] =
      "a face without a prediction is left out of mean, std, median, MAD and max, and counts as an "
      "error above every threshold in the failure rates and CED areas";
  j["overall"] = summary_json(s);
  for (const auto& [k, v] : ev.regions) j["regions"][k] = summary_json(v);
  mien::write_text_atomically(out + "/report.json", j.dump(2) + "\n");
  mien::write_text_atomically(
      out + "/summary.csv",
      "set," + summary_header(s) + "\noverall," + summary_row(s) + "\n" + [&] {
        std::string rows;
        for (const auto& [k, v] : ev.regions) rows += k + "," + summary_row(v) + "\n";
        return rows;
      }());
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
  std::ostringstream points;
  points << "point," << summary_header(s) << "\n";
  for (size_t i = 0; i < ev.points.size(); ++i)
    points << i << ',' << summary_row(ev.points[i]) << "\n";
  mien::write_text_atomically(out + "/per_point.csv", points.str());
  std::vector<double> th;
  for (int i = 0; i <= 300; ++i) th.push_back(ced_max * i / 300.0);
  const std::vector<double> ced = ced_curve(ev.errors, th);
  std::ostringstream c;
  c << "nme,fraction\n" << std::setprecision(6);
  for (size_t i = 0; i < th.size(); ++i) c << th[i] << ',' << ced[i] << '\n';
  mien::write_text_atomically(out + "/ced.csv", c.str());
  std::ostringstream title;
  const ThresholdSummary& first = s.at.front();
  title << "CED, " << s.n << " faces: mean NME " << std::setprecision(4) << s.mean << ", AUC@"
        << threshold_name(first.threshold) << " " << first.auc << ", failures "
        << first.failure_rate;
  cli::PlotSpec spec;
  spec.title = title.str();
  spec.x_label = std::string("NME (normalised by ") + normaliser_description(options.norm) +
                 (options.subset.empty() ? "" : ", " + options.subset + " points") + ")";
  spec.y_label = "fraction of faces";
  spec.x_max = ced_max;
  cli::write_plot(out + "/ced.png", {{label, th, ced}}, spec);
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
  std::string thresholds = "0.08,0.10", points = "all";
  tool.options().add_options()(
      "truth", po::value(&truth),
      "true landmarks: a folder of images with .pts, a list file or an imglab .xml")(
      "pred", po::value(&pred)->composing(),
      "folder of predicted <stem>.pts (repeatable: the folders of a sharded run, merged)")(
      "norm", cli::defaulted(&norm_name),
      "reference distance: corners (outer eye corners), pupils (eye centres), box (the true "
      "points' box diagonal) or box-area (the square root of its area)")(
      "points", cli::defaulted(&points),
      "the points the NME is over: all, or a subset of the scheme (ibug68: 51 without the jaw, 49 "
      "also without the inner mouth corners)")(
      "thresholds", cli::defaulted(&thresholds),
      "comma-separated NME thresholds of the failure rates and CED areas")(
      "scheme", cli::defaulted(&scheme_name), "landmark scheme")(
      "out,o", po::value(&out),
      "write report.json, summary.csv, per_image.csv, per_point.csv, ced.csv, ced.png and ced.svg "
      "here")("label", cli::defaulted(&label), "the curve's name in the CED plot")(
      "ced-max", cli::defaulted(&ced_max), "largest NME on the CED plot's axis");
  return tool.run(argc, argv, [&](const po::variables_map& vm) -> int {
    cli::require(vm, "truth");
    cli::require(vm, "pred");
    if (!(ced_max > 0.0 && ced_max <= 1.0)) throw cli::UsageError("--ced-max must be in (0, 1]");
    EvaluationOptions options;
    options.norm = nme_normalisation_from_string(norm_name);
    options.subset = points == "all" ? "" : points;
    const Scheme scheme = find_scheme(scheme_name);
    try {  // bad values of options are usage errors, refused before any reading
      options.thresholds = parse_thresholds(thresholds);
      evaluated_points(scheme, options.subset);
    } catch (const mien::InvalidArgument& e) {
      throw cli::UsageError(std::string(e.what()));
    }
    const LandmarkEvaluation ev = evaluate_predictions(read_dataset(truth), pred, scheme, options);
    for (const auto& why : ev.skipped) std::cerr << tool.name() << ": " << why << "\n";
    if (ev.faces.empty()) throw mien::IoError(truth + ": no faces with true landmarks");
    const ErrorSummary& s = ev.overall;
    std::cout << std::fixed << std::setprecision(4) << "faces: " << s.n
              << " (missing predictions: " << s.missing << ")\nNME (" << to_string(options.norm)
              << (options.subset.empty() ? "" : ", " + options.subset + " points") << "): mean "
              << s.mean << ", median " << s.median << " (std " << s.std << ", MAD " << s.mad
              << ", max " << s.max << "; over the " << s.n - s.missing
              << " faces with a prediction)\nfailure rate:";
    for (size_t i = 0; i < s.at.size(); ++i)
      std::cout << (i ? ", " : " ") << s.at[i].failure_rate << " at "
                << threshold_name(s.at[i].threshold);
    std::cout << " (a missing prediction is a failure)\nAUC@" << threshold_name(s.at[0].threshold)
              << ": " << s.at[0].auc;
    for (size_t i = 1; i < s.at.size(); ++i)
      std::cout << (i == 1 ? " (" : ", ") << "AUC@" << threshold_name(s.at[i].threshold) << " "
                << s.at[i].auc << (i + 1 == s.at.size() ? ")" : "");
    std::cout << "\n";
    for (const auto& [k, v] : ev.regions)
      std::cout << "  " << std::left << std::setw(6) << k << " mean " << v.mean << "\n";
    if (!out.empty())
      write_report(out, ev, options,
                   cli::report_header(tool.name(), vm, {"truth", "pred", "scheme", "config"}),
                   label, ced_max);
    return ev.skipped.empty() ? cli::kExitOk : cli::kExitSomeFailed;
  });
}
