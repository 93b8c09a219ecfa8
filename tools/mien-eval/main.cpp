// mien-eval: measures the toolkit's stages. Subcommands: landmarks, warp, ced, portrait.
#include <cstring>
#include <iostream>

#include "../common/cli.hpp"
#include "eval.hpp"
#include "mien/core/version.hpp"

int main(int argc, char** argv) {
  const char* usage =
      "usage: mien-eval COMMAND [options]\n\ncommands:\n"
      "  landmarks   NME, CED, AUC and failure rate of predicted landmarks (mien-eval landmarks "
      "--help)\n"
      "  warp        synthesised expressions against real ones: landmark error, SSIM, PSNR,\n"
      "              fold-overs (mien-eval warp --help)\n"
      "  ced         several CED curves on one plot (mien-eval ced --help)\n"
      "  portrait    the portrait filter on faces: tone shift, flat texture, edge contrast,\n"
      "              halos (mien-eval portrait --help)\n\n"
      "options:\n"
      "  -h [ --help ]  print this help and exit\n"
      "  --version      print the version and the git commit it was built from, and exit\n";
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::cout << usage;
    return argc < 2 ? mien::cli::kExitUsage : mien::cli::kExitOk;
  }
  if (std::strcmp(argv[1], "--version") == 0) {
    std::cout << mien::version_line("mien-eval") << "\n";
    return mien::cli::kExitOk;
  }
  if (std::strcmp(argv[1], "landmarks") == 0) return eval_landmarks(argc - 1, argv + 1);
  if (std::strcmp(argv[1], "warp") == 0) return eval_warp(argc - 1, argv + 1);
  if (std::strcmp(argv[1], "ced") == 0) return eval_ced(argc - 1, argv + 1);
  if (std::strcmp(argv[1], "portrait") == 0) return eval_portrait(argc - 1, argv + 1);
  std::cerr << "mien-eval: unknown command '" << argv[1] << "'\n" << usage;
  return mien::cli::kExitUsage;
}
