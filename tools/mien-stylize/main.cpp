// mien-stylize: the portrait filter (eq 14) alone, on any image (docs/cli.md).
#include <chrono>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../common/cli.hpp"
#include "../common/plot.hpp"
#include "../common/portrait_options.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/stylize/portrait_filter.hpp"

namespace cli = mien::cli;
namespace po = boost::program_options;
using namespace mien::stylize;

int main(int argc, char** argv) {
  cli::Tool tool("mien-stylize", "mien-stylize INPUT OUTPUT.png [--style " +
                                     mien::enum_choices(kPortraitStyleNames, "|") +
                                     "] [--c1 C1] [--c2 C2] [--sigma S] [--solver " +
                                     mien::enum_choices(kSolverKindNames, "|") + "] [--colour " +
                                     mien::enum_choices(kColourModeNames, "|") + "]");
  cli::PortraitOptionGroup portrait;
  std::string input, output;
  tool.options().add_options()("input", po::value(&input), "the image to filter")(
      "output", po::value(&output), "the PNG to write");
  cli::add_portrait_options(tool.options(), portrait, true);
  tool.positional().add("input", 1).add("output", 1);
  return tool.run(argc, argv, [&](const po::variables_map&) -> int {
    if (input.empty() || output.empty()) throw cli::UsageError("give INPUT and OUTPUT");
    const PortraitOptions& o = portrait.resolve();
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
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    cli::write_png(output, r.image);
    if (!tool.common().quiet) {
      std::cout << "wrote " << output << " (" << in.cols << "x" << in.rows << ", "
                << to_string(r.solve.used) << " solver";
      if (r.solve.used == SolverKind::kPcg) {
        std::cout << ", " << r.solve.iterations << " iterations, residual "
                  << r.solve.relative_residual;
      }
      std::cout << ", " << ms << " ms)\n";
    }
    if (!r.solve.converged) {
      std::cerr << tool.name() << ": " << input << ": the solver did not converge ("
                << r.solve.iterations << " iterations, residual " << r.solve.relative_residual
                << ")\n";
      return cli::kExitSomeFailed;
    }
    return cli::kExitOk;
  });
}
