#include "cli.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/core/utils/logger.hpp>

#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/core/memory_policy.hpp"
#include "mien/core/shipped_files.hpp"
#include "mien/core/temp_cleanup.hpp"
#include "mien/core/version.hpp"

namespace fs = std::filesystem;

namespace mien::cli {

void add_common_options(po::options_description& desc, CommonOptions& common) {
  desc.add_options()("help,h", "print this help and exit")(
      "version", "print the version and the git commit it was built from, and exit")(
      "quiet,q", po::bool_switch(&common.quiet), "no progress output on stderr")(
      "threads", po::value<int>(&common.threads)->default_value(0),
      "worker threads (0: all cores)")(
      "max-pixels", po::value<long long>(&common.max_pixels)->default_value(0),
      "refuse images larger than this many pixels, checked from the file's header (0: "
      "$MIEN_MAX_PIXELS, else 100000000)")(
      "config", po::value<std::string>(&common.config),
      "read further options from this file (key = value lines; the command line wins)");
}

bool parse(int argc, char** argv, const po::options_description& desc,
           const po::positional_options_description* positional, po::variables_map& vm,
           const std::string& usage_line, const CommonOptions&) {
  try {
    po::command_line_parser parser(argc, argv);
    parser.options(desc);
    if (positional) parser.positional(*positional);
    po::store(parser.run(), vm);
    if (vm.count("help")) {
      std::cout << "usage: " << usage_line << "\n\n" << desc << "\n";
      return false;
    }
    if (vm.count("version")) {
      std::cout << version_line(program_name()) << "\n";
      return false;
    }
    if (vm.count("config")) {
      const std::string path = vm["config"].as<std::string>();
      std::ifstream in(path);
      if (!in) throw UsageError("--config " + path + ": cannot open");
      po::store(po::parse_config_file(in, desc), vm);
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
  return true;
}

int run(const std::string& tool, const std::function<int()>& body,
        const po::options_description* desc, const std::string& usage_line) {
  keep_freed_memory();         // mien/memory_policy.hpp: 24 s -> 2.5 s for mien-eval warp on London
  use_pooled_image_buffers();  // and 29 650 -> 1 550 page faults for mien-stylize of 1 MP
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    if (desc) std::cerr << "usage: " << usage_line << "\n(see " << tool << " --help)\n";
    return kExitUsage;
  } catch (const mien::InvalidArgument& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    return kExitFatal;
  }
}

Tool::Tool(std::string name, std::string usage_line)
    : name_(std::move(name)), usage_(std::move(usage_line)) {}

int Tool::run(int argc, char** argv, const std::function<int(const po::variables_map&)>& body) {
  add_common_options(desc_, common_);
  const bool has_positional = positional_.max_total_count() > 0;
  return cli::run(
      name_,
      [&]() -> int {
        po::variables_map vm;
        if (!parse(argc, argv, desc_, has_positional ? &positional_ : nullptr, vm, usage_, common_))
          return kExitOk;
        if (common_.threads < 0)
          throw UsageError("--threads " + std::to_string(common_.threads) + ": must be >= 0");
        if (common_.max_pixels < 0)
          throw UsageError("--max-pixels " + std::to_string(common_.max_pixels) + ": must be >= 0");
        if (common_.max_pixels > 0) mien::set_default_max_image_pixels(common_.max_pixels);
        mien::default_max_image_pixels();  // a bad $MIEN_MAX_PIXELS is refused before the work
        mien::remove_temporaries_on_signal();
        // OpenCV's log lines ("imdecode_(''): can't read header", OpenJPEG's errors) would stand
        // beside the tool's own line naming the file; its failures reach the tool anyway.
        cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
        return body(vm);
      },
      &desc_, usage_);
}

void require(const po::variables_map& vm, const char* option) {
  if (!vm.count(option)) throw UsageError(std::string("--") + option + " is required");
}

namespace {

// The seconds between progress lines in a log: $MIEN_PROGRESS_SECONDS (a number >= 0), else 5.
std::chrono::duration<double> progress_log_interval() {
  if (const char* env = std::getenv("MIEN_PROGRESS_SECONDS")) {
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    if (end != env && *end == '\0' && v >= 0 && v < 1e6) return std::chrono::duration<double>(v);
  }
  return std::chrono::duration<double>(5.0);
}

}  // namespace

Progress::Progress(std::string tool, bool quiet)
    : tool_(std::move(tool)),
      quiet_(quiet),
      tty_(isatty(fileno(stderr)) != 0),
      log_interval_(progress_log_interval()) {}

void Progress::operator()(const std::string& stage, int done, int total) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (stage != stage_) {
    stage_ = stage;
    stage_start_ = now;
    last_print_ = tty_ ? now - std::chrono::seconds(1) : now;
    if (!tty_) std::cerr << tool_ << ": " << stage << " (" << total << ")\n";
  }
  // On a terminal one line redrawn 5 times a second; in a log file or a batch job a whole line
  // every few seconds while the stage lasts ($MIEN_PROGRESS_SECONDS, 5 by default).
  const bool finished = done >= total;
  if (tty_ ? !finished && now - last_print_ < std::chrono::milliseconds(200)
           : !finished && now - last_print_ < log_interval_)
    return;
  if (!tty_ && finished && finished_stage_ == stage) return;  // the last line once
  if (finished) finished_stage_ = stage;
  last_print_ = now;
  const double elapsed = std::chrono::duration<double>(now - stage_start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = done > 0 ? elapsed * (total - done) / done : 0.0;
  std::fprintf(stderr,
               tty_ ? "\r%s: %s %d/%d  %.1f/s, %.0fs elapsed, ETA %.0fs   "
                    : "%s: %s %d/%d, %.1f/s, %.0fs elapsed, ETA %.0fs\n",
               tool_.c_str(), stage.c_str(), done, total, rate, elapsed, eta);
  if (tty_ && done >= total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

void Progress::message(const std::string& line) const {
  if (!quiet_) std::cerr << tool_ << ": " << line << "\n";
}

std::string models_dir() {
  if (const char* env = std::getenv("MIEN_MODELS_DIR")) return env;
  return shipped_root() + "/models";
}

std::string default_asm_model() { return models_dir() + "/asm_helen68.yml"; }
std::string default_fap_table() { return models_dir() + "/fap_default.yml"; }

InputFiles::InputFiles(const std::vector<std::string>& inputs) {
  struct stat st {};
  for (const auto& in : inputs)
    if (!in.empty() && ::stat(in.c_str(), &st) == 0)
      by_inode_.emplace(std::make_pair(static_cast<unsigned long long>(st.st_dev),
                                       static_cast<unsigned long long>(st.st_ino)),
                        in);
}

void InputFiles::check(const std::string& output) const {
  struct stat st {};
  if (::stat(output.c_str(), &st) != 0) return;  // a new file replaces nothing
  const auto it = by_inode_.find(
      {static_cast<unsigned long long>(st.st_dev), static_cast<unsigned long long>(st.st_ino)});
  if (it != by_inode_.end())
    throw UsageError("output " + output + " is the input " + it->second +
                     ": refusing to overwrite it");
}

void check_unique_stems(const std::vector<std::string>& inputs) {
  std::map<std::string, std::string> by_stem;
  for (const auto& input : inputs) {
    const auto [it, fresh] = by_stem.emplace(fs::path(input).stem().string(), input);
    if (!fresh)
      throw UsageError("inputs " + it->second + " and " + input + " share the stem '" + it->first +
                       "': their outputs would be one");
  }
}

void check_not_input(const std::string& output, const std::vector<std::string>& inputs) {
  InputFiles(inputs).check(output);
}

void check_output_file(const std::string& path) {
  std::error_code ec;
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  if (fs::is_directory(path, ec)) throw IoError(path + ": cannot write: it is a folder");
  if (!fs::is_directory(dir, ec))
    throw IoError(path + ": cannot write: folder " + dir.string() + " does not exist");
  if (access(dir.c_str(), W_OK) != 0)
    throw IoError(path + ": cannot write: permission denied in " + dir.string());
}

void ensure_output_dir(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw IoError(dir + ": cannot write outputs: it is a file, not a folder");
  }
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir + ": cannot create output folder: " + ec.message());
  if (access(dir.c_str(), W_OK) != 0)
    throw IoError(dir + ": cannot write outputs: permission denied");
}

std::string version_string(const std::string& tool) { return tool + " " + mien::version(); }

}  // namespace mien::cli
