// mien-eval warp: how close synthesised expressions come to real ones (docs/cli.md).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "../common/cli.hpp"
#include "../common/option_groups.hpp"
#include "../common/plot.hpp"
#include "../common/report_header.hpp"
#include "../common/shard.hpp"
#include "eval.hpp"
#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/fap/fap_learn.hpp"
#include "mien/fap/fap_table_io.hpp"
#include "mien/fap/labelled_set.hpp"
#include "mien/fap/warp_evaluation.hpp"
#include "warp_part.hpp"

namespace cli = mien::cli;
namespace po = boost::program_options;
using namespace mien::fap;
using mien::shape::Shape;

namespace {

const std::vector<std::string> kRegions = {"mouth", "brows", "eyes", "all"};

std::string cases_csv(const std::vector<ScoredCase>& scored) {
  std::ostringstream out;
  out << "mu_x,mu_y,subject,expression";
  for (const auto& r : kRegions) out << ",error_" << r << ",baseline_" << r;
  out << ",ssim,ssim_baseline,psnr,psnr_baseline,lower_mad,lower_mad_baseline,lower_ssim,"
         "lower_ssim_baseline,eyes_mad,eyes_mad_baseline,ratio_applied,interior_applied,folded,"
         "step,error,limited,right_eye_mad,right_eye_mad_baseline,left_eye_mad,"
         "left_eye_mad_baseline\n";
  for (const auto& s : scored) {
    out << s.mu.mu_x << "," << s.mu.mu_y << "," << s.c.subject << "," << s.c.expression;
    for (const auto& r : kRegions) out << "," << s.c.error.at(r) << "," << s.c.baseline.at(r);
    const ImageScore& i = s.image;
    out << "," << i.ssim << "," << i.ssim_baseline << "," << i.psnr << "," << i.psnr_baseline << ","
        << i.lower_mad << "," << i.lower_mad_baseline << "," << i.lower_ssim << ","
        << i.lower_ssim_baseline << "," << i.eyes_mad << "," << i.eyes_mad_baseline << ","
        << i.ratio_applied << "," << i.interior_applied << "," << i.folded << "," << i.step << ",\""
        << s.error << "\",\"";
    for (size_t k = 0; k < i.limited.size(); ++k)
      out << (k ? " " : "") << i.limited[k].first << ":" << i.limited[k].second;
    out << "\"," << i.eye_mad[0] << "," << i.eye_mad_baseline[0] << "," << i.eye_mad[1] << ","
        << i.eye_mad_baseline[1] << "\n";
  }
  return out.str();
}

double lower_mad_ratio(const WarpSummary& m) {
  return m.lower_mad_baseline > 0 ? m.lower_mad / m.lower_mad_baseline : 0.0;
}

double eyes_mad_ratio(const WarpSummary& m) {
  return m.eyes_mad_baseline > 0 ? m.eyes_mad / m.eyes_mad_baseline : 0.0;
}

// One eye's figure ([0]: the scheme's right eye, the photo's left).
double eye_mad_ratio(const WarpSummary& m, int eye) {
  return m.eye_mad_baseline[eye] > 0 ? m.eye_mad[eye] / m.eye_mad_baseline[eye] : 0.0;
}

std::string summary_csv(const std::vector<WarpSummary>& summary) {
  std::ostringstream out;
  out << "expression,mu_x,mu_y,cases";
  for (const auto& r : kRegions) out << ",error_" << r << ",baseline_" << r << ",ratio_" << r;
  out << ",ssim,ssim_baseline,psnr,psnr_baseline,lower_mad,lower_mad_baseline,lower_mad_ratio,"
         "lower_ssim,lower_ssim_baseline,foldovers";
  for (const auto& r : kRegions)
    out << ",error_sd_" << r << ",ratio_" << r << "_ci_low,ratio_" << r << "_ci_high";
  out << ",lower_mad_sd,lower_mad_ratio_ci_low,lower_mad_ratio_ci_high,eyes_mad,eyes_mad_baseline,"
         "eyes_mad_ratio,eyes_mad_ratio_ci_low,eyes_mad_ratio_ci_high,right_eye_mad,"
         "right_eye_mad_baseline,right_eye_mad_ratio,left_eye_mad,left_eye_mad_baseline,"
         "left_eye_mad_ratio\n";
  for (const auto& m : summary) {
    out << m.expression << "," << m.mu.mu_x << "," << m.mu.mu_y << "," << m.cases;
    for (const auto& r : kRegions) {
      const double e = m.error.at(r), b = m.baseline.at(r);
      out << "," << e << "," << b << "," << (b > 0 ? e / b : 0);
    }
    out << "," << m.ssim << "," << m.ssim_baseline << "," << m.psnr << "," << m.psnr_baseline << ","
        << m.lower_mad << "," << m.lower_mad_baseline << "," << lower_mad_ratio(m) << ","
        << m.lower_ssim << "," << m.lower_ssim_baseline << "," << m.foldovers;
    for (const auto& r : kRegions)
      out << "," << m.error_sd.at(r) << "," << m.ratio_ci.at(r).low << "," << m.ratio_ci.at(r).high;
    out << "," << m.lower_mad_sd << "," << m.lower_mad_ratio_ci.low << ","
        << m.lower_mad_ratio_ci.high << "," << m.eyes_mad << "," << m.eyes_mad_baseline << ","
        << eyes_mad_ratio(m) << "," << m.eyes_mad_ratio_ci.low << "," << m.eyes_mad_ratio_ci.high;
    for (int e = 0; e < 2; ++e)
      out << "," << m.eye_mad[e] << "," << m.eye_mad_baseline[e] << "," << eye_mad_ratio(m, e);
    out << "\n";
  }
  return out.str();
}

nlohmann::json summary_json(const std::vector<WarpSummary>& summary) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& m : summary) {
    nlohmann::json row = {
        {"expression", m.expression}, {"mu_x", m.mu.mu_x}, {"mu_y", m.mu.mu_y}, {"cases", m.cases}};
    for (const auto& r : kRegions) {
      row["error_" + r] = m.error.at(r);
      row["baseline_" + r] = m.baseline.at(r);
      row["error_sd_" + r] = m.error_sd.at(r);
      row["ratio_" + r + "_ci95"] = {m.ratio_ci.at(r).low, m.ratio_ci.at(r).high};
    }
    row["ssim"] = m.ssim;
    row["ssim_baseline"] = m.ssim_baseline;
    row["psnr"] = m.psnr;
    row["psnr_baseline"] = m.psnr_baseline;
    row["lower_mad"] = m.lower_mad;
    row["lower_mad_baseline"] = m.lower_mad_baseline;
    row["lower_mad_ratio"] = lower_mad_ratio(m);
    row["lower_mad_sd"] = m.lower_mad_sd;
    row["lower_mad_ratio_ci95"] = {m.lower_mad_ratio_ci.low, m.lower_mad_ratio_ci.high};
    row["lower_ssim"] = m.lower_ssim;
    row["lower_ssim_baseline"] = m.lower_ssim_baseline;
    row["eyes_mad"] = m.eyes_mad;
    row["eyes_mad_baseline"] = m.eyes_mad_baseline;
    row["eyes_mad_ratio"] = eyes_mad_ratio(m);
    row["eyes_mad_ratio_ci95"] = {m.eyes_mad_ratio_ci.low, m.eyes_mad_ratio_ci.high};
    int e = 0;
    for (const char* eye : {"right_eye", "left_eye"}) {
      row[std::string(eye) + "_mad"] = m.eye_mad[e];
      row[std::string(eye) + "_mad_baseline"] = m.eye_mad_baseline[e];
      row[std::string(eye) + "_mad_ratio"] = eye_mad_ratio(m, e);
      ++e;
    }
    row["foldovers"] = m.foldovers;
    row["limited_cases"] = m.limited_cases;
    rows.push_back(row);
  }
  return rows;
}

void print_summary(const std::vector<WarpSummary>& summary) {
  std::cout << std::left << std::setw(11) << "expression" << std::setw(11) << "mu x/y"
            << std::setw(6) << "cases" << std::setw(22) << "mouth err (baseline)" << std::setw(22)
            << "brows err (baseline)" << std::setw(22) << "all err (baseline)" << std::setw(18)
            << "SSIM (baseline)" << std::setw(24) << "lower face MAD (ratio)" << std::setw(18)
            << "eyes MAD (ratio)" << std::setw(18) << "R/L eye ratio"
            << "folds\n";
  for (const auto& m : summary) {
    auto cell = [&](const std::string& r) {
      std::ostringstream c;
      c << std::fixed << std::setprecision(4) << m.error.at(r) << " (" << m.baseline.at(r) << ")";
      return c.str();
    };
    std::ostringstream mu, ss;
    mu << m.mu.mu_x << "/" << m.mu.mu_y;
    ss << std::fixed << std::setprecision(3) << m.ssim << " (" << m.ssim_baseline << ")";
    std::ostringstream mad;
    mad << std::fixed << std::setprecision(3) << m.lower_mad << " (" << lower_mad_ratio(m) << ")";
    std::ostringstream eyes;
    eyes << std::fixed << std::setprecision(3) << m.eyes_mad << " (" << eyes_mad_ratio(m) << ")";
    std::ostringstream each;
    each << std::fixed << std::setprecision(3) << eye_mad_ratio(m, 0) << "/" << eye_mad_ratio(m, 1);
    std::cout << std::left << std::setw(11) << m.expression << std::setw(11) << mu.str()
              << std::setw(6) << m.cases << std::setw(22) << cell("mouth") << std::setw(22)
              << cell("brows") << std::setw(22) << cell("all") << std::setw(18) << ss.str()
              << std::setw(24) << mad.str() << std::setw(18) << eyes.str() << std::setw(18)
              << each.str() << m.foldovers << "\n";
  }
}

// The error against the real expression (all points, over the no-change error) as a function of
// mu, one curve per expression (for mu_x = mu_y).
void write_mu_plot(const std::string& path, const std::vector<WarpSummary>& summary) {
  std::map<std::string, cli::Curve> curves;
  double y_max = 1.0, x_min = 1e9, x_max = -1e9;
  for (const auto& m : summary) {
    const double x = m.mu.mu_x;
    const double ratio = m.error.at("all") / std::max(1e-12, m.baseline.at("all"));
    cli::Curve& c = curves[m.expression];
    c.label = m.expression;
    c.x.push_back(x);
    c.y.push_back(ratio);
    y_max = std::max(y_max, ratio);
    x_min = std::min(x_min, x), x_max = std::max(x_max, x);
  }
  std::vector<cli::Curve> list;
  for (auto& [_, c] : curves) list.push_back(c);
  cli::PlotSpec spec;
  spec.title = "synthesised vs real expression, leave one subject out";
  spec.x_label = "exaggeration mu";
  spec.y_label = "landmark error / no-change error (all points)";
  spec.x_min = x_min;
  spec.x_max = x_max > x_min ? x_max : x_min + 1;
  spec.y_min = 0.0;
  spec.y_max = std::ceil(y_max * 5) / 5;
  cli::write_plot(path, list, spec);
}

// (mu_x, mu_y) pairs as a grid per expression: each cell the error over the no-change error,
// white at 1, greener below (closer to the real expression than no change), redder above; a pair
// that was not asked for is an empty cell.
cv::Mat mu_grid(const std::vector<WarpSummary>& summary) {
  std::set<double> xs, ys;
  std::map<std::string, std::map<std::pair<double, double>, double>> ratio;
  for (const auto& m : summary) {
    xs.insert(m.mu.mu_x), ys.insert(m.mu.mu_y);
    ratio[m.expression][{m.mu.mu_x, m.mu.mu_y}] =
        m.error.at("all") / std::max(1e-12, m.baseline.at("all"));
  }
  const int cw = 70, ch = 34, left = 100, top = 56, gap = 30;
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  auto title_of = [](const std::string& e) { return e + ": error / no-change error (all points)"; };
  int width = left + cw * int(xs.size()) + 20;
  for (const auto& [expression, _] : ratio) {
    int base = 0;
    width = std::max(width, 20 + cv::getTextSize(title_of(expression), font, 0.5, 1, &base).width);
  }
  const int panel_h = top + ch * int(ys.size());
  cv::Mat img((panel_h + gap) * int(ratio.size()) + 10, width, CV_8UC3, cv::Scalar::all(255));
  auto put = [&](const std::string& t, cv::Point at, double scale = 0.45) {
    cv::putText(img, t, at, font, scale, cv::Scalar::all(0), 1, cv::LINE_AA);
  };
  auto number = [](double v, int digits) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(digits) << v;
    return o.str();
  };
  // White at 1 (no better than no change), green towards 0.5 and below, red towards 1.5 and above.
  auto colour = [](double r) {
    const double t = std::clamp((r - 1.0) / 0.5, -1.0, 1.0);
    const cv::Vec3d white(255, 255, 255), green(90, 190, 60), red(70, 70, 220);
    const cv::Vec3d c = t < 0 ? white * (1 + t) + green * -t : white * (1 - t) + red * t;
    return cv::Scalar(c[0], c[1], c[2]);
  };
  int y0 = 10;
  for (const auto& [expression, cells] : ratio) {
    put(title_of(expression), {10, y0 + 18}, 0.5);
    put("mu_y \\ mu_x", {4, y0 + top - 8}, 0.4);
    int c = 0;
    for (double x : xs) put(number(x, 2), {left + c++ * cw + 18, y0 + top - 8});
    int r = 0;
    for (double y : ys) {
      put(number(y, 2), {40, y0 + top + r * ch + 22});
      c = 0;
      for (double x : xs) {
        const cv::Rect cell(left + c * cw, y0 + top + r * ch, cw - 2, ch - 2);
        const auto it = cells.find({x, y});
        if (it != cells.end()) {
          cv::rectangle(img, cell, colour(it->second), cv::FILLED);
          put(number(it->second, 3), {cell.x + 10, cell.y + 22});
        } else {
          cv::rectangle(img, cell, cv::Scalar::all(235), 1);
        }
        ++c;
      }
      ++r;
    }
    y0 += panel_h + gap;
  }
  return img;
}

cv::Mat tile(const cv::Mat& m, int h) {
  cv::Mat t;
  cv::resize(m, t, cv::Size(std::max(1, m.cols * h / std::max(1, m.rows)), h), 0, 0,
             cv::INTER_AREA);
  return t;
}

// One row per (subject, expression): neutral | synthesised at each mu | real, tiles 200 px high,
// labelled.
cv::Mat contact_sheet(const std::vector<std::vector<const ScoredCase*>>& rows) {
  const int h = 200, label_h = 24;
  std::vector<cv::Mat> lines;
  for (const auto& cases : rows) {
    const ScoredCase& first = *cases.front();
    std::vector<cv::Mat> tiles{tile(first.image.neutral, h)};
    std::ostringstream text;
    text << first.c.subject << "  " << first.c.expression << ":  neutral";
    for (const ScoredCase* s : cases) {
      tiles.push_back(tile(s->image.synthesised, h));
      text << " | mu " << s->mu.mu_x
           << (s->mu.mu_y != s->mu.mu_x ? "/" + std::to_string(s->mu.mu_y) : "");
    }
    tiles.push_back(tile(first.image.real, h));
    text << " | real";
    cv::Mat row;
    cv::hconcat(tiles, row);
    cv::Mat labelled(row.rows + label_h, row.cols, CV_8UC3, cv::Scalar(255, 255, 255));
    row.copyTo(labelled(cv::Rect(0, label_h, row.cols, row.rows)));
    cv::putText(labelled, text.str(), {6, 17}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1,
                cv::LINE_AA);
    lines.push_back(labelled);
  }
  int width = 0;
  for (const auto& l : lines) width = std::max(width, l.cols);
  for (auto& l : lines) {
    if (l.cols < width)
      cv::copyMakeBorder(l, l, 0, 0, 0, width - l.cols, cv::BORDER_CONSTANT, {255, 255, 255});
  }
  cv::Mat sheet;
  cv::vconcat(lines, sheet);
  return sheet;
}

// The first `n` (subject, expression) pairs scored at every mu, each with its cases in mu order.
std::vector<std::vector<const ScoredCase*>> sheet_rows_of(const std::vector<ScoredCase>& scored,
                                                          int n) {
  std::vector<std::pair<std::string, std::string>> order;
  std::map<std::pair<std::string, std::string>, std::vector<const ScoredCase*>> by_case;
  for (const auto& s : scored) {
    const auto key = std::make_pair(s.c.subject, s.c.expression);
    if (!by_case.count(key)) order.push_back(key);
    by_case[key].push_back(&s);
  }
  std::vector<std::vector<const ScoredCase*>> rows;
  for (const auto& key : order) {
    if (int(rows.size()) >= n) break;
    const auto& cases = by_case[key];
    if (std::all_of(cases.begin(), cases.end(),
                    [](const ScoredCase* s) { return s->error.empty(); }))
      rows.push_back(cases);
  }
  return rows;
}

// cases.csv, summary.csv, report.json (`report` plus the summary), mu.png with several mu, and
// the contact sheet of the first `sheet_rows` scored cases.
void write_outputs(const std::string& out, const std::vector<ScoredCase>& scored,
                   const std::vector<WarpSummary>& summary, nlohmann::json report, int sheet_rows) {
  report["summary"] = summary_json(summary);
  mien::write_text_atomically(out + "/cases.csv", cases_csv(scored));
  mien::write_text_atomically(out + "/summary.csv", summary_csv(summary));
  mien::write_text_atomically(out + "/report.json", report.dump(2) + "\n");
  std::set<std::pair<double, double>> mus;
  bool pairs = false;  // mu_x and mu_y differ somewhere: a grid, not a curve
  for (const auto& m : summary) {
    mus.insert({m.mu.mu_x, m.mu.mu_y});
    pairs = pairs || m.mu.mu_x != m.mu.mu_y;
  }
  if (mus.size() > 1 && pairs) cli::write_png(out + "/mu.png", mu_grid(summary));
  if (mus.size() > 1 && !pairs) write_mu_plot(out + "/mu.png", summary);
  const auto rows = sheet_rows_of(scored, sheet_rows);
  if (!rows.empty()) cli::write_png(out + "/sheet.png", contact_sheet(rows));
  std::cout << "wrote " << out << "/{report.json,cases.csv,summary.csv"
            << (rows.empty() ? "" : ",sheet.png")
            << (mus.size() > 1 ? (pairs ? ",mu.png" : ",mu.png,mu.svg") : "") << "}\n";
}

// The samples with landmarks, as the evaluation takes them; the skipped ones named on stderr.
void usable_samples(const std::vector<mien::fap::LoadedSample>& samples,
                    std::vector<LabelledShape>& set, std::vector<std::string>& images) {
  for (const auto& s : samples) {
    if (!s.skipped.empty()) {
      std::cerr << "mien-eval: skipped " << s.sample.image << ": " << s.skipped << "\n";
      continue;
    }
    set.push_back({s.sample.subject, s.sample.expression, *s.shape});
    images.push_back(s.sample.image);
  }
}

// With --learn: whether each expression's move can carry to a held-out subject at all, the
// agreement of the subjects' own moves over the scheme's groups (fap_learn.hpp), on the set the
// tables learn from. Printed, and kept in report.json under "agreement".
nlohmann::json agreement_report(const mien::shape::Scheme& scheme,
                                const std::vector<LabelledShape>& set, const LearnOptions& learn) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, a] : move_agreements(learn_fap_table(scheme, set, learn), set)) {
    j[name] = {{"agreement", a.agreement}, {"subjects", a.subjects}};
    std::cout << "agreement of the subjects' own moves, " << name << ": " << std::fixed
              << std::setprecision(2) << a.agreement << " over " << a.subjects << " subjects"
              << (a.carries() ? ""
                              : " (at most 1/n: held out, the mean move is expected to do "
                                "worse than none)")
              << "\n"
              << std::defaultfloat;
  }
  return j;
}

// The report of the cases (of one run, or of all parts merged); exit 3 if some were not scored.
int report_cases(const std::string& out, const std::vector<ScoredCase>& scored,
                 const nlohmann::json& header, int sheet_rows) {
  const auto summary = summarise_warps(scored, kRegions);
  print_summary(summary);
  write_outputs(out, scored, summary, header, sheet_rows);
  int failed = 0;
  for (const auto& s : scored) {
    if (s.error.empty()) continue;
    ++failed;
    std::cerr << "mien-eval: " << s.c.subject << " " << s.c.expression << ": " << s.error << "\n";
  }
  return failed > 0 ? cli::kExitSomeFailed : cli::kExitOk;
}

// --merge DIR ...: the parts of a sharded run, reported as one run.
int merge_parts(const std::vector<std::string>& dirs, const std::string& out, int sheet_rows) {
  std::vector<cli::WarpPart> parts;
  for (const auto& d : dirs) parts.push_back(cli::load_warp_part(d));
  nlohmann::json header;
  const auto scored = cli::merge_warp_parts(parts, dirs, sheet_rows, header);
  return report_cases(out, scored, header, sheet_rows);
}

}  // namespace

int eval_warp(int argc, char** argv) {
  cli::Tool tool("mien-eval warp",
                 "mien-eval warp --set PATH [--set ...] (--fap TABLE.yml | --learn) --out DIR "
                 "[--mu LIST | --mu-x LIST --mu-y LIST] [--shard K/N] [options]\n"
                 "       mien-eval warp --merge PART_DIR [--merge ...] --out DIR");
  std::vector<std::string> sets;
  std::string layout = to_string(SetLayout::kAuto), pattern, model_path = cli::default_asm_model(),
              scheme_name = mien::shape::kDefaultScheme, fap_path, out, shard_text;
  std::vector<std::string> merge;
  bool learn = false, plain_mesh = false;
  int sheet_rows = 4;
  std::string texture = mien::fap::to_string(WarpEvaluationOptions().texture);
  cli::MuOptionGroup mu;
  cli::LearnOptionGroup learn_group;
  cli::TextureLearnOptionGroup texture_group;
  tool.options().add_options()(
      "set", po::value(&sets)->composing(),
      "expression set(s) with subjects both neutral and expressed (repeatable)")(
      "layout", cli::defaulted(&layout), mien::enum_choices(kSetLayoutNames).c_str())(
      "pattern", po::value(&pattern),
      "read a folder's file names by this pattern ('{subject}_{expression}'; as mien-fap-learn)")(
      "model,m", cli::defaulted(&model_path), "ASM model for images without a .pts")(
      "scheme", cli::defaulted(&scheme_name), "landmark scheme (--learn)")(
      "fap", po::value(&fap_path), "evaluate this FAP table on every subject")(
      "learn", po::bool_switch(&learn),
      "leave one subject out: learn on the others, synthesise the held-out subject")(
      "sheet-rows", cli::defaulted(&sheet_rows),
      "(subject, expression) rows in the contact sheet, one column per mu")(
      "plain-mesh", po::bool_switch(&plain_mesh),
      "warp through the landmarks' mesh alone, without the finer mesh around the eyes (as "
      "mien-portrait --plain-mesh)")(
      "texture", cli::defaulted(&texture),
      ("learned textures to apply: " + mien::enum_choices(mien::fap::kTextureModeNames) +
       " (none: the paper's geometry-only warp; --learn learns them without the held-out subject)")
          .c_str())("out,o", po::value(&out),
                    "output folder: report.json, cases.csv, summary.csv, sheet.png")(
      "shard", po::value(&shard_text),
      "K/N: score only the held-out subjects of part K of N (all subjects still teach the "
      "tables) and write the part (part.json, crops/) to --out; --merge reports the parts")(
      "merge", po::value(&merge)->composing()->multitoken(),
      "part folders written with --shard (all N, in any order; repeatable): the report of one run, "
      "byte for byte");
  cli::add_mu_options(tool.options(), mu, true);
  cli::add_learn_options(tool.options(), learn_group, "--learn: ");
  cli::add_texture_learn_options(tool.options(), texture_group, "--learn: ");
  return tool.run(argc, argv, [&](const po::variables_map& vm) -> int {
    cli::require(vm, "out");
    if (sheet_rows < 0) throw cli::UsageError("--sheet-rows must be >= 0");
    if (!merge.empty()) {
      if (vm.count("set") || !shard_text.empty())
        throw cli::UsageError("--merge reports the parts' cases: give it no --set or --shard");
      cli::check_not_input(out, merge);
      cli::ensure_output_dir(out);
      return merge_parts(merge, out, sheet_rows);
    }
    cli::require(vm, "set");
    if (learn == !fap_path.empty()) throw cli::UsageError("give exactly one of --fap and --learn");
    const cli::Shard shard = cli::parse_shard(shard_text.empty() ? "1/1" : shard_text);
    WarpEvaluationOptions options;
    options.mu = mu.resolve(vm);
    options.loso.learn = learn_group.resolve();
    options.texture_learning = texture_group.resolve();
    options.threads = tool.common().threads;
    options.texture = mien::fap::texture_mode_from_string(texture);
    options.eye_skin = !plain_mesh;
    if (!shard_text.empty())
      options.holds_subject = [shard](const std::string& subject) { return shard.holds(subject); };
    FapTable table;
    mien::shape::Scheme scheme;
    if (!fap_path.empty()) {
      table = load_fap_table(fap_path);
      scheme = table.scheme;
    } else {
      scheme = mien::shape::find_scheme(scheme_name);
    }
    cli::ensure_output_dir(out);
    cli::Progress progress(tool.name(), tool.common().quiet);
    const auto samples =
        load_expression_sets(sets, mien::fap::set_layout_from_string(layout), scheme, model_path,
                             options.threads, std::ref(progress), pattern);
    std::vector<LabelledShape> set;
    std::vector<std::string> images;
    usable_samples(samples, set, images);
    // Lids re-placed from the photos teach the tables; the held-out subjects are scored on the
    // landmarks as given.
    std::vector<LabelledShape> learn_from;
    const auto lids = learn_group.lid_refinement();
    if (!learn && !lids.expressions.empty())
      throw cli::UsageError("--refine-lids changes what the tables learn: it needs --learn");
    if (learn && !lids.expressions.empty()) {
      mien::fap::check_lid_expressions(samples, lids);
      auto refined = samples;
      const auto fits = mien::fap::refine_lids(scheme, refined, lids, options.threads);
      for (const auto& s : refined)
        if (s.skipped.empty())
          learn_from.push_back({s.sample.subject, s.sample.expression, *s.shape});
      options.learn_from = &learn_from;
      std::set<std::string> faces;
      for (const auto& f : fits) faces.insert(f.image);
      if (!tool.common().quiet)
        std::cerr << "mien-eval: lids re-placed from the photos on " << faces.size() << " faces\n";
    }
    const auto scored =
        evaluate_warps(scheme, set, images, learn ? nullptr : &table, options, std::ref(progress));
    nlohmann::json j;
    j["run"] = cli::report_header(tool.name(), vm, {"set", "fap", "model", "scheme", "config"});
    j["mode"] = learn ? "leave-one-subject-out" : "given table";
    j["rule"] = learn ? learn_group.rule : to_string(table.rule);
    j["fapu"] = learn ? learn_group.fapu : to_string(table.fapu_mode);
    if (!fap_path.empty()) j["fap"] = fap_path;
    if (learn)
      j["agreement"] =
          agreement_report(scheme, learn_from.empty() ? set : learn_from, options.loso.learn);
    j["texture"] = texture;
    j["sets"] = sets;
    if (shard_text.empty()) return report_cases(out, scored, j, sheet_rows);
    cli::WarpPart part{j, shard, sheet_rows, scored};
    cli::save_warp_part(out, part, sheet_rows_of(part.scored, sheet_rows));
    std::cout << "wrote " << out << "/part.json: part " << shard.k << " of " << shard.n << ", "
              << scored.size() << " cases\n";
    return cli::kExitOk;
  });
}
