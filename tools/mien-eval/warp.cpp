// mien-eval warp: how close synthesised expressions come to real ones (docs/cli.md).
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "../common/cli.hpp"
#include "../common/expression_data.hpp"
#include "../common/plot.hpp"
#include "eval.hpp"
#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/core/parallel.hpp"
#include "mien/fap/evaluation.hpp"
#include "mien/fap/face_frame.hpp"
#include "mien/fap/fap_learn.hpp"
#include "mien/fap/fap_table_io.hpp"
#include "mien/fap/image_similarity.hpp"
#include "mien/fap/mu.hpp"
#include "mien/fap/synthesis.hpp"

namespace cli = mien::cli;
namespace po = boost::program_options;
using namespace mien::fap;
using mien::shape::Shape;

namespace {

struct Scored {
  LosoCase c;
  double mu_x = 1, mu_y = 1;
  double ssim = 0, ssim_baseline = 0, psnr = 0, psnr_baseline = 0, step = 1;
  int folded = 0;
  std::string error;
  cv::Mat neutral, synthesised, real;  // kept for the contact sheet
};

std::vector<double> parse_mu_list(const std::string& s, const char* option) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw cli::UsageError(std::string(option) + ": '" + item + "' is not a number");
    }
  }
  if (out.empty()) throw cli::UsageError(std::string(option) + ": empty list");
  return out;
}

// Cases for a given table (no hold-out): every subject with a neutral face and an expression the
// table has.
std::vector<LosoCase> table_cases(const FapTable& table, const std::vector<LabelledShape>& set,
                                  const ApplyOptions& apply, const LosoOptions& lo) {
  std::map<std::string, int> neutral;
  for (size_t i = 0; i < set.size(); ++i)
    if (set[i].expression == "neutral") neutral.emplace(set[i].subject, int(i));
  std::vector<LosoCase> out;
  std::set<std::pair<std::string, std::string>> done;
  for (size_t i = 0; i < set.size(); ++i) {
    const auto& s = set[i];
    const auto n = neutral.find(s.subject);
    if (s.expression == "neutral" || n == neutral.end() || !table.has(s.expression)) continue;
    if (!done.insert({s.subject, s.expression}).second) continue;
    LosoCase c;
    c.subject = s.subject;
    c.expression = s.expression;
    c.neutral_index = n->second;
    c.expressed_index = int(i);
    const Shape& ns = set[n->second].shape;
    c.synthesised = apply_expression(table, table.find(s.expression), ns, apply);
    c.real_aligned = rigid_alignment(table.scheme, s.shape, ns).apply(s.shape);
    c.error = region_errors(table.scheme, c.synthesised, c.real_aligned, ns, lo.regions);
    c.baseline = region_errors(table.scheme, ns, c.real_aligned, ns, lo.regions);
    out.push_back(std::move(c));
  }
  if (out.empty())
    throw mien::InvalidArgument("no subject has a neutral face and an expression the table has");
  return out;
}

// Warps the subject's neutral photo to the synthesised shape and compares it with the real photo
// (moved onto the neutral by the rigid points) inside the real face's hull.
void score_images(Scored& s, const std::vector<std::string>& images,
                  const std::vector<LabelledShape>& set, const mien::shape::Scheme& scheme) {
  const cv::Mat neutral = mien::read_image(images[s.c.neutral_index], cv::IMREAD_COLOR);
  const cv::Mat real = mien::read_image(images[s.c.expressed_index], cv::IMREAD_COLOR);
  const Shape& ns = set[s.c.neutral_index].shape;
  const Shape& rs = set[s.c.expressed_index].shape;
  const Synthesis syn = synthesise_expression(neutral, scheme, ns, s.c.synthesised);
  s.folded = syn.folded;
  s.step = syn.step;
  const auto sim = rigid_alignment(scheme, rs, ns);
  const cv::Matx23d m(sim.a, -sim.b, sim.tx, sim.b, sim.a, sim.ty);
  cv::Mat real_aligned;
  cv::warpAffine(real, real_aligned, m, neutral.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  std::vector<cv::Point> hull;
  std::vector<cv::Point> pts;
  for (int i = 0; i < s.c.real_aligned.size(); ++i)
    pts.emplace_back(int(std::lround(s.c.real_aligned.x(i))),
                     int(std::lround(s.c.real_aligned.y(i))));
  cv::convexHull(pts, hull);
  cv::Mat mask(neutral.size(), CV_8U, cv::Scalar(0));
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  s.ssim = masked_ssim(syn.image, real_aligned, mask);
  s.ssim_baseline = masked_ssim(neutral, real_aligned, mask);
  s.psnr = masked_psnr(syn.image, real_aligned, mask);
  s.psnr_baseline = masked_psnr(neutral, real_aligned, mask);
  const cv::Rect box = cv::boundingRect(hull) & cv::Rect(0, 0, neutral.cols, neutral.rows);
  s.neutral = neutral(box).clone();
  s.synthesised = syn.image(box).clone();
  s.real = real_aligned(box).clone();
}

// Rows of (neutral | synthesised | real), each tile 200 px high, labelled.
cv::Mat contact_sheet(const std::vector<const Scored*>& rows) {
  const int h = 200, label_h = 24;
  std::vector<cv::Mat> lines;
  for (const Scored* s : rows) {
    std::vector<cv::Mat> tiles;
    for (const cv::Mat* m : {&s->neutral, &s->synthesised, &s->real}) {
      cv::Mat t;
      cv::resize(*m, t, cv::Size(std::max(1, m->cols * h / std::max(1, m->rows)), h), 0, 0,
                 cv::INTER_AREA);
      tiles.push_back(t);
    }
    cv::Mat row;
    cv::hconcat(tiles, row);
    cv::Mat labelled(row.rows + label_h, row.cols, CV_8UC3, cv::Scalar(255, 255, 255));
    row.copyTo(labelled(cv::Rect(0, label_h, row.cols, row.rows)));
    std::ostringstream text;
    text << s->c.subject << "  " << s->c.expression << "  mu " << s->mu_x << "/" << s->mu_y
         << ":  neutral | synthesised | real";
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

}  // namespace

int eval_warp(int argc, char** argv) {
  const std::string tool = "mien-eval warp";
  const std::string usage = tool +
                            " --set PATH [--set ...] (--fap TABLE.yml | --learn) --out DIR "
                            "[--mu LIST | --mu-x LIST --mu-y LIST] [options]";
  cli::CommonOptions common;
  std::vector<std::string> sets;
  std::string layout = "auto", model_path = cli::default_asm_model(), scheme_name = "ibug68",
              fap_path, out, rule = "mean-shape", fapu = "paper", mu_list = "1", mu_x_list,
              mu_y_list;
  bool learn = false;
  int sheet_rows = 4;
  po::options_description desc("Options");
  desc.add_options()("set", po::value(&sets)->composing(),
                     "expression set(s) with subjects both neutral and expressed (repeatable)")(
      "layout", po::value(&layout)->default_value(layout), "auto, jaffe, folders or manifest")(
      "model,m", po::value(&model_path)->default_value(model_path),
      "ASM model for images without a .pts")(
      "scheme", po::value(&scheme_name)->default_value(scheme_name), "landmark scheme (--learn)")(
      "fap", po::value(&fap_path), "evaluate this FAP table on every subject")(
      "learn", po::bool_switch(&learn),
      "leave one subject out: learn on the others, synthesise the held-out subject")(
      "rule", po::value(&rule)->default_value(rule), "--learn: mean-shape or paired")(
      "fapu", po::value(&fapu)->default_value(fapu), "--learn: paper, inter-ocular or pixels")(
      "mu", po::value(&mu_list)->default_value(mu_list),
      "comma-separated exaggeration factors (mu_x = mu_y)")(
      "mu-x", po::value(&mu_x_list), "comma-separated mu_x (with --mu-y, pairwise)")(
      "mu-y", po::value(&mu_y_list), "comma-separated mu_y (with --mu-x, pairwise)")(
      "sheet-rows", po::value(&sheet_rows)->default_value(sheet_rows),
      "cases in the contact sheet")(
      "out,o", po::value(&out), "output folder: report.json, cases.csv, summary.csv, sheet.png");
  cli::add_common_options(desc, common);
  return cli::run(
      tool,
      [&]() -> int {
        po::variables_map vm;
        if (!cli::parse(argc, argv, desc, nullptr, vm, usage, common)) return cli::kExitOk;
        if (sets.empty()) throw cli::UsageError("--set is required");
        if (out.empty()) throw cli::UsageError("--out is required");
        if (learn == !fap_path.empty())
          throw cli::UsageError("give exactly one of --fap and --learn");
        if (mu_x_list.empty() != mu_y_list.empty())
          throw cli::UsageError("--mu-x and --mu-y go together");
        if (!mu_x_list.empty() && !vm["mu"].defaulted())
          throw cli::UsageError("give --mu or --mu-x/--mu-y, not both");
        std::vector<std::pair<double, double>> mus;
        if (mu_x_list.empty()) {
          for (double m : parse_mu_list(mu_list, "--mu")) mus.push_back({m, m});
        } else {
          const auto xs = parse_mu_list(mu_x_list, "--mu-x"),
                     ys = parse_mu_list(mu_y_list, "--mu-y");
          if (xs.size() != ys.size()) throw cli::UsageError("--mu-x and --mu-y differ in length");
          for (size_t i = 0; i < xs.size(); ++i) mus.push_back({xs[i], ys[i]});
        }
        for (const auto& [x, y] : mus) ApplyOptions{x, y}.validate();
        if (sheet_rows < 0) throw cli::UsageError("--sheet-rows must be >= 0");
        LosoOptions lo;
        lo.learn.rule = learn_rule_from_string(rule);
        lo.learn.fapu = fapu_mode_from_string(fapu);
        FapTable table;
        mien::shape::Scheme scheme;
        if (!fap_path.empty()) {
          table = load_fap_table(fap_path);
          scheme = table.scheme;
        } else {
          scheme = mien::shape::find_scheme(scheme_name);
        }
        cli::ensure_output_dir(out);
        cli::Progress progress(tool, common.quiet);
        const auto samples =
            cli::load_expression_sets(sets, mien::fap::set_layout_from_string(layout), scheme,
                                      model_path, common.threads, progress);
        std::vector<LabelledShape> set;
        std::vector<std::string> images;
        for (const auto& s : samples) {
          if (!s.skipped.empty()) {
            std::cerr << "mien-eval: skipped " << s.sample.image << ": " << s.skipped << "\n";
            continue;
          }
          set.push_back({s.sample.subject, s.sample.expression, *s.shape});
          images.push_back(s.sample.image);
        }
        std::vector<Scored> scored;
        for (const auto& [mx, my] : mus) {
          lo.apply = ApplyOptions{mx, my};
          const auto cases = learn ? leave_one_subject_out(scheme, set, lo)
                                   : table_cases(table, set, lo.apply, lo);
          for (const auto& c : cases) {
            Scored s;
            s.c = c;
            s.mu_x = mx;
            s.mu_y = my;
            scored.push_back(std::move(s));
          }
        }
        const int threads = mien::resolve_threads(common.threads);
        mien::parallel_for_progress(int(scored.size()), threads, "warping", std::ref(progress),
                                    [&](int i, int) {
                                      try {
                                        score_images(scored[i], images, set, scheme);
                                      } catch (const std::exception& e) {
                                        scored[i].error = e.what();
                                      }
                                    });
        const std::vector<std::string> regions = {"mouth", "brows", "eyes", "all"};
        // Per-case CSV.
        std::ostringstream cases_csv;
        cases_csv << "mu_x,mu_y,subject,expression";
        for (const auto& r : regions) cases_csv << ",error_" << r << ",baseline_" << r;
        cases_csv << ",ssim,ssim_baseline,psnr,psnr_baseline,folded,step,error\n";
        for (const auto& s : scored) {
          cases_csv << s.mu_x << "," << s.mu_y << "," << s.c.subject << "," << s.c.expression;
          for (const auto& r : regions)
            cases_csv << "," << s.c.error.at(r) << "," << s.c.baseline.at(r);
          cases_csv << "," << s.ssim << "," << s.ssim_baseline << "," << s.psnr << ","
                    << s.psnr_baseline << "," << s.folded << "," << s.step << ",\"" << s.error
                    << "\"\n";
        }
        // Summary per expression and mu.
        struct Sum {
          int n = 0, n_images = 0, folded = 0;
          std::map<std::string, double> e, b;
          double ssim = 0, ssim_b = 0, psnr = 0, psnr_b = 0;
        };
        std::map<std::tuple<std::string, double, double>, Sum> sums;
        int failed = 0;
        for (const auto& s : scored) {
          Sum& m = sums[{s.c.expression, s.mu_x, s.mu_y}];
          ++m.n;
          for (const auto& r : regions) m.e[r] += s.c.error.at(r), m.b[r] += s.c.baseline.at(r);
          if (!s.error.empty()) {
            ++failed;
            continue;
          }
          ++m.n_images;
          m.folded += s.folded;
          m.ssim += s.ssim, m.ssim_b += s.ssim_baseline;
          m.psnr += s.psnr, m.psnr_b += s.psnr_baseline;
        }
        std::ostringstream summary_csv;
        summary_csv << "expression,mu_x,mu_y,cases";
        for (const auto& r : regions)
          summary_csv << ",error_" << r << ",baseline_" << r << ",ratio_" << r;
        summary_csv << ",ssim,ssim_baseline,psnr,psnr_baseline,foldovers\n";
        nlohmann::json j;
        j["mode"] = learn ? "leave-one-subject-out" : "given table";
        j["rule"] = learn ? rule : to_string(table.rule);
        j["fapu"] = learn ? fapu : to_string(table.fapu_mode);
        if (!fap_path.empty()) j["fap"] = fap_path;
        j["sets"] = sets;
        j["summary"] = nlohmann::json::array();
        std::cout << std::left << std::setw(11) << "expression" << std::setw(11) << "mu x/y"
                  << std::setw(6) << "cases" << std::setw(22) << "mouth err (baseline)"
                  << std::setw(22) << "brows err (baseline)" << std::setw(22)
                  << "all err (baseline)" << std::setw(18) << "SSIM (baseline)"
                  << "folds\n";
        for (const auto& [key, m] : sums) {
          const auto& [expr, mx, my] = key;
          summary_csv << expr << "," << mx << "," << my << "," << m.n;
          nlohmann::json row = {{"expression", expr}, {"mu_x", mx}, {"mu_y", my}, {"cases", m.n}};
          for (const auto& r : regions) {
            const double e = m.e.at(r) / m.n, b = m.b.at(r) / m.n;
            summary_csv << "," << e << "," << b << "," << (b > 0 ? e / b : 0);
            row["error_" + r] = e;
            row["baseline_" + r] = b;
          }
          const double k = std::max(1, m.n_images);
          summary_csv << "," << m.ssim / k << "," << m.ssim_b / k << "," << m.psnr / k << ","
                      << m.psnr_b / k << "," << m.folded << "\n";
          row["ssim"] = m.ssim / k;
          row["ssim_baseline"] = m.ssim_b / k;
          row["psnr"] = m.psnr / k;
          row["psnr_baseline"] = m.psnr_b / k;
          row["foldovers"] = m.folded;
          j["summary"].push_back(row);
          auto cell = [&](const std::string& r) {
            std::ostringstream c;
            c << std::fixed << std::setprecision(4) << m.e.at(r) / m.n << " (" << m.b.at(r) / m.n
              << ")";
            return c.str();
          };
          std::ostringstream mu, ss;
          mu << mx << "/" << my;
          ss << std::fixed << std::setprecision(3) << m.ssim / k << " (" << m.ssim_b / k << ")";
          std::cout << std::left << std::setw(11) << expr << std::setw(11) << mu.str()
                    << std::setw(6) << m.n << std::setw(22) << cell("mouth") << std::setw(22)
                    << cell("brows") << std::setw(22) << cell("all") << std::setw(18) << ss.str()
                    << m.folded << "\n";
        }
        mien::write_text_atomically(out + "/cases.csv", cases_csv.str());
        mien::write_text_atomically(out + "/summary.csv", summary_csv.str());
        mien::write_text_atomically(out + "/report.json", j.dump(2) + "\n");
        // With several mu: the error against the real expression (all points, over the no-change
        // error) as a function of mu, one curve per expression.
        if (mus.size() > 1) {
          std::map<std::string, cli::Curve> curves;
          double y_max = 1.0, x_min = 1e9, x_max = -1e9;
          for (const auto& [key, m] : sums) {
            const auto& [expr, mx, my] = key;
            const double x = mx;  // mu_x (mu_y differs only with --mu-x/--mu-y pairs)
            const double ratio = m.e.at("all") / std::max(1e-12, m.b.at("all"));
            cli::Curve& c = curves[expr];
            c.label = expr;
            c.x.push_back(x);
            c.y.push_back(ratio);
            y_max = std::max(y_max, ratio);
            x_min = std::min(x_min, x), x_max = std::max(x_max, x);
          }
          std::vector<cli::Curve> list;
          for (auto& [_, c] : curves) list.push_back(c);
          cli::PlotSpec spec;
          spec.title = "synthesised vs real expression, leave one subject out";
          spec.x_label = "exaggeration mu (mu_x)";
          spec.y_label = "landmark error / no-change error (all points)";
          spec.x_min = x_min;
          spec.x_max = x_max > x_min ? x_max : x_min + 1;
          spec.y_min = 0.0;
          spec.y_max = std::ceil(y_max * 5) / 5;
          cli::write_png(out + "/mu.png", cli::plot_curves(list, spec));
        }
        std::vector<const Scored*> rows;
        for (const auto& s : scored)
          if (s.error.empty() && int(rows.size()) < sheet_rows) rows.push_back(&s);
        if (!rows.empty()) cli::write_png(out + "/sheet.png", contact_sheet(rows));
        std::cout << "wrote " << out << "/{report.json,cases.csv,summary.csv"
                  << (rows.empty() ? "" : ",sheet.png") << (mus.size() > 1 ? ",mu.png" : "")
                  << "}\n";
        for (const auto& s : scored)
          if (!s.error.empty())
            std::cerr << "mien-eval: " << s.c.subject << " " << s.c.expression << ": " << s.error
                      << "\n";
        return failed > 0 ? cli::kExitSomeFailed : cli::kExitOk;
      },
      &desc, usage);
}
