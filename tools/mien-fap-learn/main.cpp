// mien-fap-learn: learns FAP tables (eq 5-7) from a labelled expression set (docs/cli.md).
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "../common/cli.hpp"
#include "../common/option_groups.hpp"
#include "../common/plot.hpp"
#include "../common/report_header.hpp"
#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/fap/fap_learn.hpp"
#include "mien/fap/fap_table.hpp"
#include "mien/fap/fap_table_io.hpp"
#include "mien/fap/labelled_set.hpp"
#include "saved_landmarks.hpp"

namespace cli = mien::cli;
namespace po = boost::program_options;
using namespace mien::fap;

namespace {

// Point lists as the paper prints them: runs as ranges ("48-67", "21, 22").
std::string format_points(const std::vector<int>& points) {
  std::ostringstream out;
  for (size_t i = 0; i < points.size();) {
    size_t j = i;
    while (j + 1 < points.size() && points[j + 1] == points[j] + 1) ++j;
    if (!out.str().empty()) out << ", ";
    if (j > i + 1) {
      out << points[i] << "-" << points[j];
    } else {
      out << points[i];
      if (j == i + 1) out << ", " << points[j];
    }
    i = j + 1;
  }
  return out.str();
}

// Table 1 of the paper, from the scheme.
void print_table1(const mien::shape::Scheme& scheme) {
  std::cout << "Table 1 (scheme " << scheme.name << ", 0-based points)\n"
            << "FAP  Control FDP                          FAPU     Orient\n";
  for (const auto& g : scheme.fap_groups) {
    std::cout << std::left << std::setw(5) << g.id << std::setw(37) << format_points(g.points)
              << std::setw(9) << g.fapu << (g.axis == "x" ? "X-axis" : "Y-axis") << "\n";
  }
}

// The learned T of each group: mean |T| over its points along its axis (signs differ within a
// group: the two mouth corners move apart), and the mean spread over subjects.
void print_learned(const FapTable& t) {
  std::cout << "Learned T (" << to_string(t.rule) << " rule, " << to_string(t.fapu_mode)
            << " units): mean |T| over each group's points along its axis, +- mean spread over "
               "subjects\n";
  std::cout << std::left << std::setw(12) << "expression" << std::setw(9) << "subjects";
  for (const auto& g : t.scheme.fap_groups)
    std::cout << std::setw(18) << ("FAP" + std::to_string(g.id) + " " + g.name).substr(0, 17);
  std::cout << "\n";
  for (const auto& e : t.expressions) {
    std::cout << std::left << std::setw(12) << e.name << std::setw(9) << e.n_subjects;
    for (const auto& g : t.scheme.fap_groups) {
      const GroupStatistics st = group_statistics(t, e, g);
      std::ostringstream cell;
      cell << std::fixed << std::setprecision(3) << st.mean_abs_t << " +-" << std::setprecision(2)
           << st.mean_spread;
      std::cout << std::setw(18) << cell.str();
    }
    std::cout << "\n";
  }
}

// Table 1 as CSV: fap, name, control points (0-based, the paper's ranges), fapu, axis.
std::string table1_csv(const mien::shape::Scheme& scheme) {
  std::ostringstream out;
  out << "fap,name,control_points,fapu,axis\n";
  for (const auto& g : scheme.fap_groups) {
    std::string points = format_points(g.points);  // "48, 54" -> "48; 54": no quoting
    for (auto& c : points)
      if (c == ',') c = ';';
    out << g.id << "," << g.name << "," << points << "," << g.fapu << ","
        << (g.axis == "x" ? "X" : "Y") << "\n";
  }
  return out.str();
}

// Whether each expression's move carries to a new face: the agreement of the subjects' own moves
// over every group (fap_learn.hpp), and a warning where the mean of the others' moves would do
// worse than no move on a left-out subject.
void print_agreement(const std::string& tool, const FapTable& t,
                     const std::vector<LabelledShape>& set) {
  std::cout << "Agreement of the subjects' own moves over every group (1: alike, 0: unrelated; "
               "the mean move carries to a left-out subject above 1/n):\n";
  for (const auto& [name, a] : move_agreements(t, set)) {
    std::ostringstream figures;
    figures << std::fixed << std::setprecision(2) << a.agreement << " over " << a.subjects
            << " subjects (1/n " << 1.0 / a.subjects << ")";
    std::cout << "  " << name << ": " << figures.str() << "\n";
    if (!a.carries())
      std::cerr << tool << ": warning: " << name << ": the subjects' own moves do not agree, "
                << figures.str() << ": held out, its mean move is expected to do worse than none\n";
  }
}

// The learned T per expression and group: mean |T| over the group's points along its axis, the
// mean spread over subjects, the mean signed T, and the agreement of the subjects' own moves.
std::string groups_csv(const FapTable& t, const std::vector<LabelledShape>& set) {
  std::ostringstream out;
  out << "expression,subjects,fap,group,axis,unit,mean_abs_t,mean_t,mean_spread,agreement,"
         "agreement_subjects\n";
  for (const auto& e : t.expressions) {
    for (const auto& g : t.scheme.fap_groups) {
      const GroupStatistics st = group_statistics(t, e, g);
      const MoveAgreement a = move_agreement(t, set, e.name, {g});
      out << e.name << "," << e.n_subjects << "," << g.id << "," << g.name << "," << g.axis << ","
          << st.unit << "," << st.mean_abs_t << "," << st.mean_t << "," << st.mean_spread << ","
          << a.agreement << "," << a.subjects << "\n";
    }
  }
  return out.str();
}

// Where each image's landmarks came from: counts, skips on stderr, and (with --sources) a line
// per image. Returns the number skipped.
int print_sources(const std::string& tool, const std::vector<LoadedSample>& samples,
                  const std::string& model_path, bool per_image) {
  int from_pts = 0, fitted = 0, skipped = 0;
  for (const auto& s : samples) {
    if (!s.skipped.empty()) {
      ++skipped;
      std::cerr << tool << ": skipped " << s.sample.image << ": " << s.skipped << "\n";
    } else if (s.source == "fitted") {
      ++fitted;
    } else {
      ++from_pts;
    }
    if (per_image && s.skipped.empty())
      std::cout << s.sample.image << "\t" << s.sample.subject << "\t" << s.sample.expression << "\t"
                << (s.source == "fitted" ? "fitted" : ".pts") << "\n";
  }
  std::cout << "images: " << samples.size() << " (" << from_pts << " with .pts, " << fitted
            << " fitted with " << model_path << ", " << skipped << " skipped)\n";
  return skipped;
}

// Before any work: no output (the table, --report, --groups, --table1) may land on an input: a
// set or manifest, an image, its landmarks or the .pts beside it, the model, the scheme file.
void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& sets,
                   SetLayout layout, const std::string& pattern, const std::string& model_path,
                   const std::string& scheme_name) {
  std::vector<std::string> inputs = sets;
  inputs.insert(inputs.end(), {model_path, scheme_name});
  for (const auto& set : sets) {
    for (const auto& e : read_expression_set(set, layout, pattern)) {
      inputs.insert(inputs.end(),
                    {e.image, e.landmarks,
                     std::filesystem::path(e.image).replace_extension(".pts").string()});
    }
  }
  const cli::InputFiles files(inputs);
  for (const auto& out : outputs) {
    if (out.empty()) continue;
    files.check(out);
    cli::check_output_file(out);
  }
}

// One row per learned texture: the ratio image (grey 128 = no change, +-0.35 in log to black and
// white) and the mouth interior at a face luma of 150, each 2x.
cv::Mat texture_sheet(const TextureModel& textures) {
  std::vector<cv::Mat> rows;
  for (const auto& t : textures.expressions) {
    cv::Mat ratio, interior(textures.frame.size, CV_8UC3, cv::Scalar(255, 255, 255));
    t.log_ratio.convertTo(ratio, CV_8U, 128 / 0.35, 128);
    cv::cvtColor(ratio, ratio, cv::COLOR_GRAY2BGR);
    if (!t.interior.empty()) t.interior.convertTo(interior(t.interior_box), CV_8UC3, 150);
    cv::Mat row;
    cv::hconcat(ratio, interior, row);
    cv::resize(row, row, cv::Size(), 2, 2, cv::INTER_NEAREST);
    cv::Mat labelled(row.rows + 24, row.cols, CV_8UC3, cv::Scalar(255, 255, 255));
    row.copyTo(labelled(cv::Rect(0, 24, row.cols, row.rows)));
    cv::putText(labelled, t.name + ": ratio image | mouth interior", {6, 17},
                cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
    rows.push_back(labelled);
  }
  cv::Mat sheet;
  cv::vconcat(rows, sheet);
  return sheet;
}

// What each expression's texture was learned from.
void print_textures(const TextureModel& textures) {
  for (const auto& t : textures.expressions)
    std::cout << "texture " << t.name << ": ratio image from " << t.n_pairs << " photo pairs, "
              << (t.interior.empty() ? "no mouth interior (" : "mouth interior from ") << t.n_open
              << " open mouths" << (t.interior.empty() ? ", 3 needed)\n" : "\n");
}

// What the lid search found, per expression and eye: the mean opening (a share of the neutral's) as
// given and as found.
void print_lids(const std::vector<mien::fap::LidFit>& lids) {
  using Key = std::pair<std::string, std::string>;  // expression, eye
  std::map<Key, std::pair<double, double>> sums;
  std::map<Key, int> counts;
  for (const auto& f : lids) {
    const Key key{f.expression, f.eye};
    sums[key].first += f.given_opening;
    sums[key].second += f.fitted_opening;
    ++counts[key];
  }
  for (const auto& [key, s] : sums) {
    const int n = counts[key];
    std::cout << "lids from the photos, " << key.first << ", " << key.second << ": " << n
              << " photos, mean opening " << std::fixed << std::setprecision(2) << s.first / n
              << " of the neutral's as given, " << s.second / n << " as found\n";
    std::cout.unsetf(std::ios::fixed);
  }
}

void write_report(const std::string& path, const std::vector<LoadedSample>& samples,
                  const std::vector<mien::fap::LidFit>& lids, nlohmann::json run) {
  nlohmann::json images = nlohmann::json::array();
  for (const auto& s : samples) {
    images.push_back({{"image", s.sample.image},
                      {"subject", s.sample.subject},
                      {"expression", s.sample.expression},
                      {"source", s.source},
                      {"skipped", s.skipped}});
  }
  nlohmann::json lid_fits = nlohmann::json::array();
  for (const auto& f : lids) {
    lid_fits.push_back({{"image", f.image},
                        {"expression", f.expression},
                        {"eye", f.eye},
                        {"upper_closed", f.upper},
                        {"lower_closed", f.lower},
                        {"given_opening", f.given_opening},
                        {"fitted_opening", f.fitted_opening},
                        {"given_cost", f.given_cost},
                        {"fitted_cost", f.fitted_cost}});
  }
  const nlohmann::json j = {
      {"run", std::move(run)}, {"images", std::move(images)}, {"lids", std::move(lid_fits)}};
  mien::write_text_atomically(path, j.dump(2) + "\n");
}

}  // namespace

int main(int argc, char** argv) {
  cli::Tool tool("mien-fap-learn", "mien-fap-learn --set PATH [--set PATH ...] [--layout " +
                                       mien::enum_choices(kSetLayoutNames, "|") +
                                       "] [--model ASM.yml] --out TABLE.yml [options]");
  std::vector<std::string> sets;
  std::string layout = to_string(SetLayout::kAuto), pattern, model_path = cli::default_asm_model(),
              scheme_name = mien::shape::kDefaultScheme, out, expressions, report_path, table1_path,
              groups_path, texture_sheet_path, save_landmarks_dir, overlay_dir;
  cli::LearnOptionGroup learn;
  cli::TextureLearnOptionGroup texture_learn;
  bool show_sources = false, no_textures = false;
  tool.options().add_options()("set", po::value(&sets)->composing(),
                               "a labelled expression set: a folder (JAFFE names, or one folder "
                               "per expression) or a CSV manifest (repeatable: the sets are "
                               "pooled)")("layout", cli::defaulted(&layout),
                                          mien::enum_choices(kSetLayoutNames).c_str())(
      "pattern", po::value(&pattern),
      "read a folder's file names by this pattern: {subject}, {expression} and {*} (ignored) in "
      "the stem, e.g. '{subject}_{expression}' for subject01_happy.png (the pattern layout)")(
      "model,m", cli::defaulted(&model_path), "ASM model for images without a .pts")(
      "scheme", cli::defaulted(&scheme_name),
      "landmark scheme (FAPU and FAP groups): a shipped name or a .yml path")(
      "out,o", po::value(&out), "the FAP table to write (.yml)")(
      "expressions", po::value(&expressions),
      "comma-separated expressions to learn (default: all but neutral)")(
      "sources", po::bool_switch(&show_sources),
      "print where each image's landmarks came from (.pts or fitted)")(
      "report", po::value(&report_path), "also write per-image sources and skips as JSON")(
      "table1", po::value(&table1_path),
      "write the scheme's Table 1 as CSV (alone, without --set, it only does that)")(
      "groups", po::value(&groups_path), "write the learned T per expression and group as CSV")(
      "no-textures", po::bool_switch(&no_textures),
      "learn the landmark moves only, not the expressions' ratio images and mouth interiors")(
      "texture-sheet", po::value(&texture_sheet_path),
      "draw the learned ratio images and mouth interiors into this image (.png or .jpg)")(
      "save-landmarks", po::value(&save_landmarks_dir),
      "write the landmarks learned from (given or fitted) into this folder: "
      "<subject>_<expression>_<stem>.pts and landmarks.csv, a manifest --set reads back")(
      "overlay", po::value(&overlay_dir),
      "draw each image's landmarks on it into this folder (<subject>_<expression>_<stem>.jpg)");
  cli::add_learn_options(tool.options(), learn);
  cli::add_texture_learn_options(tool.options(), texture_learn);
  return tool.run(argc, argv, [&](const po::variables_map& vm) -> int {
    if (sets.empty() && !table1_path.empty() && out.empty()) {
      check_outputs({table1_path}, {}, SetLayout::kAuto, "", model_path, scheme_name);
      const auto scheme = mien::shape::find_scheme(scheme_name);
      mien::write_text_atomically(table1_path, table1_csv(scheme));
      print_table1(scheme);
      std::cout << "wrote " << table1_path << "\n";
      return cli::kExitOk;
    }
    cli::require(vm, "set");
    cli::require(vm, "out");
    learn.learn.expressions = cli::expression_list(expressions);
    const LearnOptions& lo = learn.resolve();
    TextureLearnOptions to = texture_learn.resolve();
    const SetLayout set_layout = set_layout_from_string(layout);
    const auto scheme = mien::shape::find_scheme(scheme_name);
    if (!texture_sheet_path.empty()) cli::check_image_path(texture_sheet_path);
    check_outputs({out, report_path, groups_path, table1_path, texture_sheet_path}, sets,
                  set_layout, pattern, model_path, scheme_name);
    cli::Progress progress(tool.name(), tool.common().quiet);
    auto samples = load_expression_sets(sets, set_layout, scheme, model_path, tool.common().threads,
                                        std::ref(progress), pattern);
    const int skipped = print_sources(tool.name(), samples, model_path, show_sources);
    const auto lid_options = learn.lid_refinement();
    std::vector<mien::fap::LidFit> lids;
    if (!lid_options.expressions.empty()) {
      mien::fap::check_lid_expressions(samples, lid_options);
      lids = mien::fap::refine_lids(scheme, samples, lid_options, tool.common().threads);
      print_lids(lids);
    }
    mien::fap_learn::check_saved_outputs(save_landmarks_dir, overlay_dir, samples, sets);
    const std::vector<LabelledShape> shapes = labelled_shapes(samples);
    FapTable table = learn_fap_table(scheme, shapes, lo);
    table.provenance =
        mien::provenance_now(cli::version_string(tool.name()), samples_digest(samples));
    if (!no_textures) {
      to.threads = tool.common().threads;
      learn_textures(table, texture_photos(samples, tool.common().threads), to);
    }
    save_fap_table(out, table);
    std::cout << "neutral: " << table.n_neutral_images << " images of " << table.n_neutral_subjects
              << " subjects\n";
    print_table1(scheme);
    print_learned(table);
    print_agreement(tool.name(), table, shapes);
    print_textures(table.textures);
    if (!table1_path.empty()) mien::write_text_atomically(table1_path, table1_csv(scheme));
    if (!groups_path.empty()) mien::write_text_atomically(groups_path, groups_csv(table, shapes));
    std::cout << "wrote " << out << "\n";
    if (!report_path.empty())
      write_report(report_path, samples, lids,
                   cli::report_header(tool.name(), vm, {"set", "model", "scheme", "config"}));
    if (!save_landmarks_dir.empty()) {
      mien::fap_learn::save_landmarks(save_landmarks_dir, samples);
      std::cout << "wrote " << save_landmarks_dir << "/landmarks.csv and its .pts\n";
    }
    if (!overlay_dir.empty()) {
      const int n =
          mien::fap_learn::write_overlays(overlay_dir, samples, scheme, tool.common().threads);
      std::cout << "wrote " << n << " overlays into " << overlay_dir << "\n";
    }
    if (!texture_sheet_path.empty() && !table.textures.empty()) {
      cli::write_image(texture_sheet_path, texture_sheet(table.textures));
      std::cout << "wrote " << texture_sheet_path << "\n";
    }
    // The table is made from what could be used; a skipped image is still a failed item.
    return skipped > 0 ? cli::kExitSomeFailed : cli::kExitOk;
  });
}
