// mien-eval landmarks: NME, CED, AUC and failure rate of predicted landmarks against the truth.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../common/cli.hpp"
#include "../common/plot.hpp"
#include "eval.hpp"
#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/shape/landmark_io.hpp"
#include "mien/shape/metrics.hpp"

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
          {"median", num(s.median)},
          {"failure_rate_0.08", s.failure_rate_008},
          {"failure_rate_0.10", s.failure_rate_010},
          {"auc_0.08", s.auc_008}};
}

}  // namespace

int eval_landmarks(int argc, char** argv) {
  const std::string tool = "mien-eval landmarks";
  const std::string usage =
      tool + " --truth DIR|LIST --pred DIR [--norm corners|pupils|box] [--out DIR]";
  cli::CommonOptions common;
  std::string truth, pred, norm_name = "corners", out, scheme_name = "ibug68", label = "mien ASM";
  double ced_max = 0.15;
  po::options_description desc("Options");
  desc.add_options()("truth", po::value(&truth),
                     "true landmarks: a folder of images with .pts, a list file or an imglab .xml")(
      "pred", po::value(&pred), "folder of predicted <stem>.pts")(
      "norm", po::value(&norm_name)->default_value(norm_name),
      "reference distance: corners (outer eye corners), pupils (eye centres) or box (box "
      "diagonal)")("scheme", po::value(&scheme_name)->default_value(scheme_name),
                   "landmark scheme")("out,o", po::value(&out),
                                      "write report.json, per_image.csv, ced.csv and ced.png here")(
      "label", po::value(&label)->default_value(label), "the curve's name in the CED plot")(
      "ced-max", po::value(&ced_max)->default_value(ced_max), "largest NME on the CED plot's axis");
  cli::add_common_options(desc, common);
  return cli::run(
      tool,
      [&]() -> int {
        po::variables_map vm;
        if (!cli::parse(argc, argv, desc, nullptr, vm, usage, common)) return cli::kExitOk;
        if (truth.empty() || pred.empty()) throw cli::UsageError("--truth and --pred are required");
        if (!(ced_max > 0.0 && ced_max <= 1.0))
          throw cli::UsageError("--ced-max must be in (0, 1]");
        const NmeNormalisation norm = nme_normalisation_from_string(norm_name);
        const Scheme scheme = find_scheme(scheme_name);
        if (!fs::is_directory(pred))
          throw mien::IoError(pred + ": predictions folder does not exist");
        const std::vector<ListEntry> entries = read_dataset(truth);
        struct Row {
          std::string stem;
          double nme = kMissing;
          std::map<std::string, double> regions;
          std::string note;
        };
        std::vector<Row> rows;
        int bad_truth = 0;
        for (const auto& e : entries) {
          Row r;
          r.stem = file_stem(e.image);
          std::optional<Shape> t;
          try {
            t = load_landmarks(e, scheme.n_points);
          } catch (const std::exception& ex) {
            std::cerr << tool << ": " << ex.what() << "\n";
            ++bad_truth;
            continue;
          }
          if (!t) continue;  // an image without truth is not part of the evaluation
          const std::string p = pred + "/" + r.stem + ".pts";
          try {
            if (!fs::exists(p)) throw mien::IoError(p + ": no prediction");
            const Shape s = read_pts(p, scheme.n_points);
            r.nme = nme(s, *t, scheme, norm);
            for (const auto& [name, idx] : scheme.regions)
              r.regions[name] = nme(s, *t, scheme, norm, idx);
          } catch (const std::exception& ex) {
            r.note = ex.what();
            for (const auto& [name, idx] : scheme.regions) r.regions[name] = kMissing;
          }
          rows.push_back(std::move(r));
        }
        if (rows.empty()) throw mien::IoError(truth + ": no faces with true landmarks");
        std::vector<double> errors;
        std::map<std::string, std::vector<double>> region_errors;
        for (const auto& r : rows) {
          errors.push_back(r.nme);
          for (const auto& [k, v] : r.regions) region_errors[k].push_back(v);
        }
        const ErrorSummary s = summarise_errors(errors);
        std::cout << std::fixed << std::setprecision(4) << "faces: " << s.n
                  << " (missing predictions: " << s.missing << ")\nNME (" << to_string(norm)
                  << "): mean " << s.mean << ", median " << s.median
                  << "\nfailure rate: " << s.failure_rate_008 << " at 0.08, " << s.failure_rate_010
                  << " at 0.10\nAUC@0.08: " << s.auc_008 << "\n";
        for (const auto& [k, v] : region_errors) {
          std::cout << "  " << std::left << std::setw(6) << k << " mean "
                    << summarise_errors(v).mean << "\n";
        }
        if (!out.empty()) {
          cli::ensure_output_dir(out);
          nlohmann::json j;
          j["normalisation"] = to_string(norm);
          j["truth"] = truth;
          j["pred"] = pred;
          j["overall"] = summary_json(s);
          for (const auto& [k, v] : region_errors)
            j["regions"][k] = summary_json(summarise_errors(v));
          mien::write_text_atomically(out + "/report.json", j.dump(2) + "\n");
          std::ostringstream per;
          per << "image,nme";
          for (const auto& [k, v] : region_errors) per << ',' << k;
          per << ",note\n" << std::setprecision(6);
          for (const auto& r : rows) {
            per << r.stem << ',' << r.nme;
            for (const auto& [k, v] : r.regions) per << ',' << v;
            per << ",\"" << r.note << "\"\n";
          }
          mien::write_text_atomically(out + "/per_image.csv", per.str());
          std::vector<double> th;
          for (int i = 0; i <= 300; ++i) th.push_back(ced_max * i / 300.0);
          const std::vector<double> ced = ced_curve(errors, th);
          std::ostringstream c;
          c << "nme,fraction\n" << std::setprecision(6);
          for (size_t i = 0; i < th.size(); ++i) c << th[i] << ',' << ced[i] << '\n';
          mien::write_text_atomically(out + "/ced.csv", c.str());
          std::ostringstream title;
          title << "CED, " << s.n << " faces: mean NME " << std::setprecision(4) << s.mean
                << ", AUC(0.08) " << s.auc_008 << ", failures(>0.08) " << s.failure_rate_008;
          cli::PlotSpec spec;
          spec.title = title.str();
          spec.x_label = std::string("NME (normalised by ") +
                         (norm == NmeNormalisation::kOuterCorners ? "outer eye corners"
                          : norm == NmeNormalisation::kPupils     ? "eye centres"
                                                                  : "box diagonal") +
                         ")";
          spec.y_label = "fraction of faces";
          spec.x_max = ced_max;
          cli::write_png(out + "/ced.png", cli::plot_curves({{label, th, ced}}, spec));
        }
        return bad_truth > 0 ? cli::kExitSomeFailed : cli::kExitOk;
      },
      &desc, usage);
}
