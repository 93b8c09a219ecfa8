// mien-portrait: the main job. A neutral photo -> landmarks (ASM) -> expression landmarks (FAP
// tables, eq 8) -> expression photos (mesh and piecewise-affine warp, eq 9-11) -> portraits
// (eq 14), and a sheet laid out as the paper's Figure 4 (docs/cli.md).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "../common/cli.hpp"
#include "../common/option_groups.hpp"
#include "../common/plot.hpp"
#include "../common/report_header.hpp"
#include "../common/shard.hpp"
#include "../common/sheet.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/core/parallel.hpp"
#include "mien/fap/expression_set.hpp"
#include "mien/fap/fap_table.hpp"
#include "mien/fap/fap_table_io.hpp"
#include "mien/fap/mu.hpp"
#include "mien/fap/synthesis.hpp"
#include "mien/portrait/pipeline.hpp"
#include "mien/shape/landmark_io.hpp"
#include "mien/stylize/portrait_filter.hpp"
#include "outputs.hpp"

namespace cli = mien::cli;
namespace portrait_tool = mien::portrait_tool;
using mien::portrait::Pipeline;
using mien::portrait::PipelineOptions;
using mien::portrait::PipelineResult;
using mien::portrait::StageError;
namespace fs = std::filesystem;
namespace po = boost::program_options;
using mien::shape::Shape;

namespace {

// Where --figure writes the sheet of the (single) input, and how wide.
struct Figure {
  std::string path;
  int width = 0;
};

// What every input's outputs share beyond the pipeline: the figure, --overlay, the run header.
struct RunExtras {
  Figure figure;
  bool overlay = false;
  nlohmann::json run;
};

// One input: read, run, write, report. Throws StageError or IoError.
void process(const std::string& tool, const std::string& input, const std::string& pts,
             const std::string& dir, Pipeline& pipeline, bool quiet, const RunExtras& extras) {
  const Figure& figure = extras.figure;
  const auto t0 = std::chrono::steady_clock::now();
  cv::Mat photo;
  std::optional<Shape> landmarks;
  try {
    photo = mien::read_image(input, cv::IMREAD_COLOR);
  } catch (const std::exception& e) {
    throw StageError("read", e.what());
  }
  if (!pts.empty()) {
    try {
      landmarks = mien::shape::read_pts(pts, pipeline.table().scheme.n_points);
    } catch (const std::exception& e) {
      throw StageError("landmarks", e.what());
    }
  }
  const PipelineResult r = pipeline.run(photo, landmarks);
  const PipelineOptions& o = pipeline.options();
  for (const auto& w : r.warnings) std::cerr << tool << ": " << input << ": " << w << "\n";
  if (!r.solver_failures.empty()) throw StageError("stylize", r.solver_failures.front());
  const std::string source = pts.empty() ? r.landmarks : "from " + pts;
  const double writing_ms = portrait_tool::write_input_folder(
      dir, {input, source, extras.run, extras.overlay ? &pipeline.table().scheme : nullptr}, r, o);
  if (!figure.path.empty())
    cli::write_image(figure.path, cli::figure_at_width(cli::figure4_sheet(r), figure.width));
  if (quiet) return;
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::cout << input << ": landmarks " << (pts.empty() ? r.landmarks : "from " + pts) << "; "
            << o.expressions.size() << " expressions" << (o.stylize ? " and portraits" : "")
            << " in " << std::fixed << std::setprecision(0) << ms << " ms (landmarks "
            << r.landmarks_ms << ", expressions " << r.expressions_ms << ", portraits "
            << r.portraits_ms << ", writing " << writing_ms << ") -> " << dir << "/\n";
}

// No output may land on any input, two inputs may not share a folder, and a folder an earlier
// run wrote is replaced only if it holds nothing else: checked for the whole batch before any work.
void check_outputs(const std::string& out, const std::vector<std::string>& inputs,
                   const std::vector<std::string>& all_inputs, const PipelineOptions& options,
                   bool overlay) {
  const auto names = portrait_tool::output_names(options.expressions, options.stylize, overlay);
  const cli::InputFiles files(all_inputs);
  cli::check_unique_stems(inputs);
  for (const auto& input : inputs) {
    const std::string dir = out + "/" + mien::shape::file_stem(input);
    for (const auto& n : names) files.check(dir + "/" + n);
    portrait_tool::check_replaceable(dir, names);
  }
}

// The pipeline's options from the command line's; throws UsageError for what cannot be made.
PipelineOptions pipeline_options(const mien::fap::ApplyOptions& mu, bool stylize,
                                 cli::PortraitOptionGroup& portrait, const std::string& expressions,
                                 int threads) {
  PipelineOptions options;
  options.mu = mu;
  options.stylize = stylize;
  if (options.stylize) options.portrait = portrait.resolve();
  options.expressions = cli::expression_list(expressions);
  if (options.expressions.empty()) throw cli::UsageError("--expressions is empty");
  if (std::count(options.expressions.begin(), options.expressions.end(), "neutral"))
    throw cli::UsageError("--expressions: neutral is always made");
  options.threads = mien::resolve_threads(threads);
  return options;
}

// The table and, when landmarks must be found, the model; an expression the table lacks is a
// usage error, a model of another scheme an invalid argument.
void load_models(const std::string& fap_path, const std::string& model_path, bool need_model,
                 const PipelineOptions& options, mien::fap::FapTable& table,
                 mien::shape::AsmModel& model) {
  table = mien::fap::load_fap_table(fap_path);
  for (const auto& e : options.expressions) {
    try {
      table.find(e);
    } catch (const mien::InvalidArgument& ex) {
      throw cli::UsageError(fap_path + ": " + ex.what());
    }
  }
  if (!need_model) return;
  model = mien::shape::load_model(model_path);
  if (model.scheme.name != table.scheme.name) {
    throw mien::InvalidArgument(fap_path + ": the table's scheme is " + table.scheme.name +
                                ", the model's (" + model_path + ") is " + model.scheme.name);
  }
}

// Every input in turn; a failure of one is named with its stage and the batch goes on. Returns
// the number of failed inputs.
int run_batch(const std::string& tool, const std::vector<std::string>& inputs,
              const std::vector<std::string>& pts, const std::string& out, Pipeline& pipeline,
              bool quiet, const RunExtras& extras) {
  int failed = 0;
  for (size_t i = 0; i < inputs.size(); ++i) {
    const std::string dir = out + "/" + mien::shape::file_stem(inputs[i]);
    try {
      process(tool, inputs[i], pts.empty() ? "" : pts[i], dir, pipeline, quiet, extras);
    } catch (const StageError& e) {
      ++failed;
      std::cerr << tool << ": " << inputs[i] << ": " << e.what() << "\n";
    } catch (const mien::IoError& e) {
      ++failed;
      std::cerr << tool << ": " << inputs[i] << ": write: " << e.what() << "\n";
    } catch (const std::exception& e) {  // whatever else one input raises ends only that input
      ++failed;
      std::cerr << tool << ": " << inputs[i] << ": " << e.what() << "\n";
    }
  }
  return failed;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Tool tool("mien-portrait",
                 "mien-portrait --input IMAGE... --out DIR [--model ASM.yml] [--fap TABLE.yml] "
                 "[--expressions LIST] [--mu M | --mu-x X --mu-y Y] [--no-stylize] "
                 "[--pts FILE...]");
  std::vector<std::string> inputs, pts;
  PipelineOptions defaults;
  std::string out, model_path = cli::default_asm_model(), fap_path = cli::default_fap_table(),
                   expressions, texture = mien::fap::to_string(defaults.texture),
                   shard_text = "1/1";
  for (const auto& e : defaults.expressions) expressions += (expressions.empty() ? "" : ",") + e;
  bool no_stylize = false, plain_mesh = false;
  RunExtras extras;
  Figure& figure = extras.figure;
  cli::MuOptionGroup mu;
  cli::PortraitOptionGroup portrait;
  tool.options().add_options()("input,i", po::value(&inputs)->composing(),
                               "neutral photos (also as positional arguments)")(
      "out,o", po::value(&out), "output folder: <stem>/ per input")(
      "model,m", cli::defaulted(&model_path), "the ASM model")("fap", cli::defaulted(&fap_path),
                                                               "the FAP table")(
      "expressions,e", cli::defaulted(&expressions),
      "comma-separated expressions to make (names as in the table: happy, sad, ...)")(
      "no-stylize", po::bool_switch(&no_stylize), "expression photos only, no portraits")(
      "plain-mesh", po::bool_switch(&plain_mesh),
      "warp through the landmarks' mesh alone, without the finer mesh around the eyes (the "
      "paper's mesh; its lids bend at their landmarks)")(
      "texture", cli::defaulted(&texture),
      ("the table's learned textures to apply: " +
       mien::enum_choices(mien::fap::kTextureModeNames) + " (none: the paper's geometry-only warp)")
          .c_str())("pts", po::value(&pts)->composing(),
                    "landmarks to use instead of fitting: one .pts per input, in order")(
      "figure", po::value(&figure.path),
      "also write the Figure 4 sheet of the one input here (.png or .jpg), e.g. for a paper")(
      "figure-width", cli::defaulted(&figure.width), "--figure: scaled to this width (0: as made)")(
      "overlay", po::bool_switch(&extras.overlay),
      "also write <name>_landmarks.png per frame: its photo with the landmarks drawn (the "
      "neutral's "
      "fitted or given, each expression's moved)")(
      "shard", cli::defaulted(&shard_text),
      "make part K of N of the inputs only (K/N, by the digest of each file stem: the parts' "
      "outputs together are one run's; docs/cli.md, \"Batches on a cluster\")");
  cli::add_mu_options(tool.options(), mu, false);
  cli::add_portrait_options(tool.options(), portrait, false);
  tool.positional().add("input", -1);
  return tool.run(argc, argv, [&](const po::variables_map& vm) -> int {
    if (inputs.empty()) throw cli::UsageError("give at least one --input");
    cli::require(vm, "out");
    const auto mus = mu.resolve(vm);
    if (mus.size() != 1) throw cli::UsageError("--mu: give one value (mien-eval warp sweeps mu)");
    const cli::Shard shard = cli::parse_shard(shard_text);
    if (!pts.empty() && pts.size() != inputs.size())
      throw cli::UsageError("--pts: " + std::to_string(pts.size()) + " files for " +
                            std::to_string(inputs.size()) + " inputs (one per input)");
    if (!figure.path.empty() && inputs.size() != 1)
      throw cli::UsageError("--figure: give exactly one input");
    if (figure.width < 0) throw cli::UsageError("--figure-width must be >= 0");
    if (no_stylize && !portrait.given(vm).empty())
      throw cli::UsageError("--no-stylize contradicts the portrait options given");
    PipelineOptions options =
        pipeline_options(mus.front(), !no_stylize, portrait, expressions, tool.common().threads);
    options.texture = mien::fap::texture_mode_from_string(texture);
    options.synthesis.eye_skin = !plain_mesh;
    mien::fap::FapTable table;
    mien::shape::AsmModel model;
    load_models(fap_path, model_path, pts.empty(), options, table, model);
    Pipeline pipeline(table, pts.empty() ? &model : nullptr, options);
    std::vector<std::string> all_inputs = inputs;
    all_inputs.insert(all_inputs.end(), pts.begin(), pts.end());
    all_inputs.push_back(fap_path);
    all_inputs.push_back(model_path);
    check_outputs(out, inputs, all_inputs, options, extras.overlay);
    if (!figure.path.empty()) {
      cli::check_image_path(figure.path);
      cli::check_not_input(figure.path, all_inputs);
    }
    {  // after the checks, which see every input whatever the part
      std::vector<std::string> part_inputs, part_pts;
      for (size_t i : cli::shard_indices(shard, inputs)) {
        part_inputs.push_back(inputs[i]);
        if (!pts.empty()) part_pts.push_back(pts[i]);
      }
      inputs = std::move(part_inputs);
      pts = std::move(part_pts);
    }
    cli::ensure_output_dir(out);
    extras.run =
        cli::report_header(tool.name(), vm, {"model", "fap", "config"}, {"input", "pts", "figure"});
    const int failed =
        run_batch(tool.name(), inputs, pts, out, pipeline, tool.common().quiet, extras);
    if (failed > 0)
      std::cerr << tool.name() << ": " << failed << " of " << inputs.size() << " inputs failed\n";
    return failed > 0 ? cli::kExitSomeFailed : cli::kExitOk;
  });
}
