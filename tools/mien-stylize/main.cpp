// mien-stylize: the portrait filter (eq 14) alone, on any image (docs/cli.md).
#include <chrono>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../common/cli.hpp"
#include "../common/plot.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/stylize/portrait_filter.hpp"

namespace cli = mien::cli;
namespace po = boost::program_options;
using namespace mien::stylize;

int main(int argc, char** argv) {
  const std::string tool = "mien-stylize";
  const std::string usage = tool +
                            " INPUT OUTPUT.png [--c1 C1] [--c2 C2] [--sigma S] "
                            "[--solver auto|dct|pcg] [--colour luminance|per-channel]";
  cli::CommonOptions common;
  PortraitOptions o;
  std::string input, output, solver = "auto", colour = "luminance";
  po::options_description desc("Options");
  desc.add_options()("input", po::value(&input), "the image to filter")(
      "output", po::value(&output), "the PNG to write")(
      "c1", po::value(&o.c1)->default_value(o.c1),
      "data weight (>= 0): how closely the result keeps the input's colours")(
      "c2", po::value(&o.c2)->default_value(o.c2), "contrast exaggeration of long edges (>= 1)")(
      "sigma", po::value(&o.sigma)->default_value(o.sigma),
      "abstraction (> 0): larger removes more edges (luminance units per px)")(
      "solver", po::value(&solver)->default_value(solver), "auto, dct or pcg")(
      "colour", po::value(&colour)->default_value(colour),
      "luminance (filter the luma, keep the chroma) or per-channel")(
      "length-passes", po::value(&o.edges.length_passes)->default_value(o.edges.length_passes),
      "long edges: the tangent integration reaches about 2^passes px each way")(
      "tolerance", po::value(&o.solver.tolerance)->default_value(o.solver.tolerance),
      "pcg: relative residual to stop at")(
      "max-iterations", po::value(&o.solver.max_iterations)->default_value(o.solver.max_iterations),
      "pcg: iteration cap");
  cli::add_common_options(desc, common);
  po::positional_options_description pos;
  pos.add("input", 1).add("output", 1);
  return cli::run(
      tool,
      [&]() -> int {
        po::variables_map vm;
        if (!cli::parse(argc, argv, desc, &pos, vm, usage, common)) return cli::kExitOk;
        if (input.empty() || output.empty()) throw cli::UsageError("give INPUT and OUTPUT");
        o.solver.kind = solver_kind_from_string(solver);
        o.colour = colour_mode_from_string(colour);
        o.validate();
        cli::check_not_input(output, {input});
        const cv::Mat image = mien::read_image(input, cv::IMREAD_UNCHANGED);
        cv::Mat in = image;
        if (in.depth() != CV_8U) {
          throw mien::FormatError(input + ": " + std::to_string(8 * in.elemSize1()) +
                                  "-bit images are not supported (8-bit grey or colour)");
        }
        if (in.channels() == 4) cv::cvtColor(in, in, cv::COLOR_BGRA2BGR);
        const auto t0 = std::chrono::steady_clock::now();
        const PortraitResult r = stylize(in, o);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        cli::write_png(output, r.image);
        if (!common.quiet) {
          std::cout << "wrote " << output << " (" << in.cols << "x" << in.rows << ", "
                    << to_string(r.solve.used) << " solver";
          if (r.solve.used == SolverKind::kPcg) {
            std::cout << ", " << r.solve.iterations << " iterations, residual "
                      << r.solve.relative_residual;
          }
          std::cout << ", " << ms << " ms)\n";
        }
        if (!r.solve.converged) {
          std::cerr << tool << ": " << input << ": the solver did not converge ("
                    << r.solve.iterations << " iterations, residual " << r.solve.relative_residual
                    << ")\n";
          return cli::kExitSomeFailed;
        }
        return cli::kExitOk;
      },
      &desc, usage);
}
