// mien-portrait: the main job. A neutral photo -> landmarks (ASM) -> expression landmarks (FAP
// tables, eq 8) -> expression photos (mesh and piecewise-affine warp, eq 9-11) -> portraits
// (eq 14), and a sheet laid out as the paper's Figure 4 (docs/cli.md).
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "../common/cli.hpp"
#include "../common/plot.hpp"
#include "../common/sheet.hpp"
#include "mien/core/error.hpp"
#include "mien/fap/expression_set.hpp"
#include "mien/fap/fap_table.hpp"
#include "mien/fap/synthesis.hpp"
#include "mien/core/image_io.hpp"
#include "mien/core/parallel.hpp"
#include "mien/shape/landmark_io.hpp"
#include "mien/shape/landmarker.hpp"
#include "mien/stylize/portrait_filter.hpp"

namespace cli = mien::cli;
namespace fs = std::filesystem;
namespace po = boost::program_options;
using mien::shape::Shape;

namespace {

// A stage's failure: reported as "<input>: <stage>: <reason>".
struct StageError : std::runtime_error {
  StageError(const std::string& stage, const std::string& reason)
      : std::runtime_error(stage + ": " + reason) {}
};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(mien::fap::normalise_expression(item));
  return out;
}

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

struct Job {
  const mien::shape::AsmModel* model = nullptr;  // null with --pts
  const mien::fap::FapTable* table = nullptr;
  std::vector<std::string> expressions;
  mien::fap::ApplyOptions mu;
  bool stylize = true;
  mien::stylize::PortraitOptions portrait;
  int threads = 1;
};

struct Outcome {
  std::vector<std::string> warnings;  // stage: reason, for problems that did not stop the input
  std::string landmarks;              // where the landmarks came from
  double ms = 0, landmarks_ms = 0, expressions_ms = 0, portraits_ms = 0, writing_ms = 0;
};

Outcome process(const std::string& input, const std::string& pts, const std::string& dir,
                const Job& job) {
  const auto t0 = std::chrono::steady_clock::now();
  Outcome out;
  cv::Mat photo;
  try {
    photo = mien::read_image(input, cv::IMREAD_COLOR);
  } catch (const std::exception& e) {
    throw StageError("read", e.what());
  }
  Shape neutral;
  auto stage_start = std::chrono::steady_clock::now();
  if (!pts.empty()) {
    try {
      neutral = mien::shape::read_pts(pts, job.table->scheme.n_points);
    } catch (const std::exception& e) {
      throw StageError("landmarks", e.what());
    }
    out.landmarks = "from " + pts;
  } else {
    cv::Mat gray;
    cv::cvtColor(photo, gray, cv::COLOR_BGR2GRAY);
    const mien::shape::FaceDetector detector(job.model->detector);
    const auto located = mien::shape::locate_landmarks(*job.model, detector, gray);
    if (!located.fit) throw StageError("landmarks", "no face found");
    neutral = located.fit->shape;
    out.landmarks = "fitted (" + std::to_string(located.n_faces) + " face" +
                    (located.n_faces > 1 ? "s, the largest used)" : ")");
  }
  out.landmarks_ms = ms_since(stage_start);
  stage_start = std::chrono::steady_clock::now();
  cli::ensure_output_dir(dir);
  std::vector<std::string> names = {"neutral"};
  std::vector<cv::Mat> photos = {photo};
  std::vector<Shape> shapes = {neutral};
  for (const auto& e : job.expressions) {
    const Shape target =
        mien::fap::apply_expression(*job.table, job.table->find(e), neutral, job.mu);
    const auto s = mien::fap::synthesise_expression(photo, job.table->scheme, neutral, target);
    if (s.step < 1.0) {
      std::ostringstream w;
      w << "mesh: " << e << ": " << s.folded
        << " triangle(s) would fold over; fold-over limited mu to " << std::setprecision(3)
        << s.step << " of the requested move";
      out.warnings.push_back(w.str());
    }
    names.push_back(e);
    photos.push_back(s.image);
    shapes.push_back(s.shape);
  }
  out.expressions_ms = ms_since(stage_start);
  stage_start = std::chrono::steady_clock::now();
  std::vector<cv::Mat> portraits(names.size());
  std::vector<std::string> solver_problems(names.size());
  if (job.stylize) {
    mien::parallel_for(int(names.size()), job.threads, [&](int i) {
      const auto r = mien::stylize::stylize(photos[i], job.portrait);
      portraits[i] = r.image;
      if (!r.solve.converged) {
        std::ostringstream w;
        w << "stylize: " << names[i] << ": the solver did not converge (" << r.solve.iterations
          << " iterations, relative residual " << r.solve.relative_residual << ")";
        solver_problems[i] = w.str();
      }
    });
  }
  out.portraits_ms = ms_since(stage_start);
  stage_start = std::chrono::steady_clock::now();
  // The sheet shows the face, as Figure 4 does: a square of 1.8 times the landmarks' box.
  const cv::Rect2d lm = neutral.bounding_box();
  const double side = 1.8 * std::max(lm.width, lm.height);
  const cv::Rect face = cv::Rect(int(lm.x + lm.width / 2 - side / 2),
                                 int(lm.y + lm.height / 2 - side / 2), int(side), int(side)) &
                        cv::Rect(0, 0, photo.cols, photo.rows);
  std::vector<cli::SheetColumn> columns;
  for (size_t i = 0; i < names.size(); ++i) {
    mien::shape::write_pts(dir + "/" + names[i] + ".pts", shapes[i]);
    columns.push_back({names[i], photos[i](face), job.stylize ? portraits[i](face) : cv::Mat()});
  }
  // PNG encoding is the slowest part of writing: spread it over the threads.
  std::vector<std::pair<std::string, cv::Mat>> pngs;
  for (size_t i = 0; i < names.size(); ++i) {
    pngs.push_back({dir + "/" + names[i] + ".png", photos[i]});
    if (job.stylize) pngs.push_back({dir + "/" + names[i] + "_portrait.png", portraits[i]});
  }
  pngs.push_back({dir + "/sheet.png", cli::figure4_sheet(columns)});
  std::vector<std::string> write_errors(pngs.size());
  mien::parallel_for(int(pngs.size()), job.threads, [&](int i) {
    try {
      cli::write_png(pngs[i].first, pngs[i].second);
    } catch (const std::exception& e) {
      write_errors[i] = e.what();
    }
  });
  for (const auto& e : write_errors)
    if (!e.empty()) throw mien::IoError(e);
  out.writing_ms = ms_since(stage_start);
  for (const auto& p : solver_problems)
    if (!p.empty()) throw StageError("stylize", p.substr(std::string("stylize: ").size()));
  out.ms = ms_since(t0);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string tool = "mien-portrait";
  const std::string usage = tool +
                            " --input IMAGE... --out DIR [--model ASM.yml] [--fap TABLE.yml] "
                            "[--expressions LIST] [--mu M | --mu-x X --mu-y Y] [--no-stylize] "
                            "[--pts FILE...]";
  cli::CommonOptions common;
  std::vector<std::string> inputs, pts;
  std::string out, model_path = cli::default_asm_model(), fap_path = cli::default_fap_table(),
                   expressions = "happy,sad,surprised", solver = "auto", colour = "luminance";
  double mu = 1.0, mu_x = 1.0, mu_y = 1.0;
  bool no_stylize = false;
  Job job;
  po::options_description desc("Options");
  desc.add_options()("input,i", po::value(&inputs)->composing(),
                     "neutral photos (also as positional arguments)")(
      "out,o", po::value(&out), "output folder: <stem>/ per input")(
      "model,m", po::value(&model_path)->default_value(model_path), "the ASM model")(
      "fap", po::value(&fap_path)->default_value(fap_path), "the FAP table")(
      "expressions,e", po::value(&expressions)->default_value(expressions),
      "comma-separated expressions to make (names as in the table: happy, sad, ...)")(
      "mu", po::value(&mu)->default_value(mu), "exaggeration factor (eq 8), mu_x = mu_y")(
      "mu-x", po::value(&mu_x), "exaggeration along x (with --mu-y)")(
      "mu-y", po::value(&mu_y), "exaggeration along y (with --mu-x)")(
      "no-stylize", po::bool_switch(&no_stylize), "expression photos only, no portraits")(
      "pts", po::value(&pts)->composing(),
      "landmarks to use instead of fitting: one .pts per input, in order")(
      "c1", po::value(&job.portrait.c1)->default_value(job.portrait.c1), "portrait data weight")(
      "c2", po::value(&job.portrait.c2)->default_value(job.portrait.c2),
      "portrait long-edge contrast (>= 1)")(
      "sigma", po::value(&job.portrait.sigma)->default_value(job.portrait.sigma),
      "portrait abstraction")("solver", po::value(&solver)->default_value(solver),
                              "auto, dct or pcg")(
      "colour", po::value(&colour)->default_value(colour), "luminance or per-channel");
  cli::add_common_options(desc, common);
  po::positional_options_description pos;
  pos.add("input", -1);
  return cli::run(
      tool,
      [&]() -> int {
        po::variables_map vm;
        if (!cli::parse(argc, argv, desc, &pos, vm, usage, common)) return cli::kExitOk;
        if (inputs.empty()) throw cli::UsageError("give at least one --input");
        if (out.empty()) throw cli::UsageError("--out is required");
        const bool per_axis = vm.count("mu-x") || vm.count("mu-y");
        if (per_axis && !vm["mu"].defaulted())
          throw cli::UsageError("give --mu or --mu-x/--mu-y, not both");
        if (per_axis && !(vm.count("mu-x") && vm.count("mu-y")))
          throw cli::UsageError("--mu-x and --mu-y go together");
        if (!pts.empty() && pts.size() != inputs.size())
          throw cli::UsageError("--pts: " + std::to_string(pts.size()) + " files for " +
                                std::to_string(inputs.size()) + " inputs (one per input)");
        if (no_stylize && (!vm["c1"].defaulted() || !vm["c2"].defaulted() ||
                           !vm["sigma"].defaulted() || !vm["solver"].defaulted()))
          throw cli::UsageError("--no-stylize contradicts the portrait options given");
        job.mu = per_axis ? mien::fap::ApplyOptions{mu_x, mu_y} : mien::fap::ApplyOptions{mu, mu};
        job.mu.validate();
        job.stylize = !no_stylize;
        job.portrait.solver.kind = mien::stylize::solver_kind_from_string(solver);
        job.portrait.colour = mien::stylize::colour_mode_from_string(colour);
        job.portrait.validate();
        job.expressions = split_list(expressions);
        if (job.expressions.empty()) throw cli::UsageError("--expressions is empty");
        const mien::fap::FapTable table = mien::fap::load_fap_table(fap_path);
        for (const auto& e : job.expressions) {
          if (e == "neutral") throw cli::UsageError("--expressions: neutral is always made");
          try {
            table.find(e);
          } catch (const mien::InvalidArgument& ex) {
            throw cli::UsageError(fap_path + ": " + ex.what());
          }
        }
        job.table = &table;
        mien::shape::AsmModel model;
        if (pts.empty()) {
          model = mien::shape::load_model(model_path);
          if (model.scheme.name != table.scheme.name) {
            throw mien::InvalidArgument(fap_path + ": the table's scheme is " + table.scheme.name +
                                        ", the model's (" + model_path + ") is " +
                                        model.scheme.name);
          }
          job.model = &model;
        }
        job.threads = mien::resolve_threads(common.threads);
        // No output may land on any input: checked for the whole batch before any work.
        std::vector<std::string> all_inputs = inputs;
        all_inputs.insert(all_inputs.end(), pts.begin(), pts.end());
        all_inputs.push_back(fap_path);
        all_inputs.push_back(model_path);
        std::vector<std::string> names = {"neutral"};
        names.insert(names.end(), job.expressions.begin(), job.expressions.end());
        for (const auto& input : inputs) {
          const std::string dir = out + "/" + mien::shape::file_stem(input);
          cli::check_not_input(dir + "/sheet.png", all_inputs);
          for (const auto& n : names)
            for (const char* suffix : {".png", ".pts", "_portrait.png"})
              cli::check_not_input(dir + "/" + n + suffix, all_inputs);
        }
        cli::ensure_output_dir(out);
        int failed = 0;
        for (size_t i = 0; i < inputs.size(); ++i) {
          const std::string stem = mien::shape::file_stem(inputs[i]);
          const std::string dir = out + "/" + stem;
          try {
            const Outcome o = process(inputs[i], pts.empty() ? "" : pts[i], dir, job);
            for (const auto& w : o.warnings)
              std::cerr << tool << ": " << inputs[i] << ": " << w << "\n";
            if (!common.quiet) {
              std::cout << inputs[i] << ": landmarks " << o.landmarks << "; "
                        << job.expressions.size() << " expressions"
                        << (job.stylize ? " and portraits" : "") << " in " << std::fixed
                        << std::setprecision(0) << o.ms << " ms (landmarks " << o.landmarks_ms
                        << ", expressions " << o.expressions_ms << ", portraits " << o.portraits_ms
                        << ", writing " << o.writing_ms << ") -> " << dir << "/\n";
            }
          } catch (const StageError& e) {
            ++failed;
            std::cerr << tool << ": " << inputs[i] << ": " << e.what() << "\n";
          } catch (const mien::IoError& e) {
            ++failed;
            std::cerr << tool << ": " << inputs[i] << ": write: " << e.what() << "\n";
          }
        }
        if (failed > 0)
          std::cerr << tool << ": " << failed << " of " << inputs.size() << " inputs failed\n";
        return failed > 0 ? cli::kExitSomeFailed : cli::kExitOk;
      },
      &desc, usage);
}
