// mien-eval ced: several CED curves (from `mien-eval landmarks --out`'s ced.csv) on one plot.
#include <fstream>
#include <iostream>
#include <sstream>

#include "../common/cli.hpp"
#include "../common/option_groups.hpp"
#include "../common/plot.hpp"
#include "eval.hpp"
#include "mien/core/error.hpp"

namespace cli = mien::cli;
namespace po = boost::program_options;

namespace {

cli::Curve read_ced(const std::string& label, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw mien::IoError(path + ": cannot open CED file");
  cli::Curve c;
  c.label = label;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line_no == 1) {
      if (line.rfind("nme,fraction", 0) != 0)
        throw mien::FormatError(path + ":1: expected the header 'nme,fraction'");
      continue;
    }
    if (line.empty()) continue;
    std::istringstream ss(line);
    double x = 0, y = 0;
    char comma = 0;
    if (!(ss >> x >> comma >> y) || comma != ',')
      throw mien::FormatError(path + ":" + std::to_string(line_no) + ": expected nme,fraction");
    c.x.push_back(x);
    c.y.push_back(y);
  }
  if (c.x.empty()) throw mien::FormatError(path + ": no CED points");
  return c;
}

}  // namespace

int eval_ced(int argc, char** argv) {
  cli::Tool tool("mien-eval ced",
                 "mien-eval ced --curve LABEL=CED.csv [--curve ...] --out PLOT.png");
  std::vector<std::string> curves;
  std::string out, title = "Cumulative error distribution";
  double x_max = 0.15;
  tool.options().add_options()("curve", po::value(&curves)->composing(),
                               "LABEL=FILE: a ced.csv written by mien-eval landmarks (repeatable)")(
      "out,o", po::value(&out), "the PNG to write (and the same plot as SVG beside it)")(
      "title", cli::defaulted(&title), "plot title")("x-max", cli::defaulted(&x_max),
                                                     "largest NME on the axis");
  return tool.run(argc, argv, [&](const po::variables_map& vm) -> int {
    if (curves.empty()) throw cli::UsageError("give at least one --curve LABEL=FILE");
    cli::require(vm, "out");
    if (!(x_max > 0)) throw cli::UsageError("--x-max must be > 0");
    if (out.size() < 4 || out.compare(out.size() - 4, 4, ".png") != 0)
      throw cli::UsageError("--out " + out + ": the plot is written as .png (and .svg beside it)");
    std::vector<cli::Curve> list;
    for (const auto& c : curves) {
      const auto eq = c.find('=');
      if (eq == std::string::npos || eq == 0)
        throw cli::UsageError("--curve '" + c + "': expected LABEL=FILE");
      cli::check_not_input(out, {c.substr(eq + 1)});
      list.push_back(read_ced(c.substr(0, eq), c.substr(eq + 1)));
    }
    cli::PlotSpec spec;
    spec.title = title;
    spec.x_label = "NME (normalised by outer eye corners)";
    spec.y_label = "fraction of faces";
    spec.x_max = x_max;
    cli::write_plot(out, list, spec);
    if (!tool.common().quiet) std::cout << "wrote " << out << "\n";
    return cli::kExitOk;
  });
}
