// What every mien tool shares: exit codes, error reporting, common options, progress, paths.
#pragma once

#include <boost/program_options.hpp>
#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace mien::cli {

namespace po = boost::program_options;

// Exit codes, the same for every tool (docs/cli.md).
constexpr int kExitOk = 0;
constexpr int kExitFatal = 1;       // an input or output problem stopped the tool
constexpr int kExitUsage = 2;       // bad arguments: usage was printed
constexpr int kExitSomeFailed = 3;  // a batch finished, but some items failed

// Thrown for contradictory or missing arguments: printed with the usage, exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CommonOptions {
  int threads = 0;
  long long max_pixels = 0;  // 0: mien::default_max_image_pixels()
  bool quiet = false;
  std::string config;
};

// Adds --help, --quiet, --threads, --max-pixels, --config to `desc`.
void add_common_options(po::options_description& desc, CommonOptions& common);

// Parses argv (and the --config file, whose values come after the command line's), handles
// --help (prints usage, returns false). Throws UsageError for bad arguments.
bool parse(int argc, char** argv, const po::options_description& desc,
           const po::positional_options_description* positional, po::variables_map& vm,
           const std::string& usage_line, const CommonOptions& common);

// Runs the tool's body, turning exceptions into one line on stderr and the documented exit code.
int run(const std::string& tool, const std::function<int()>& body,
        const po::options_description* desc = nullptr, const std::string& usage_line = "");

// The skeleton every tool shares: its options, the common ones, parsing (with --help and
// --config), and the body run under run()'s error handling. A tool adds its options, then calls
// run(); the body gets the parsed options.
class Tool {
 public:
  Tool(std::string name, std::string usage_line);
  po::options_description& options() { return desc_; }
  po::positional_options_description& positional() { return positional_; }
  const CommonOptions& common() const { return common_; }
  const std::string& name() const { return name_; }
  int run(int argc, char** argv, const std::function<int(const po::variables_map&)>& body);

 private:
  std::string name_, usage_;
  CommonOptions common_;
  po::options_description desc_{"Options"};
  po::positional_options_description positional_;
};

// Throws UsageError "--<option> is required" unless the option was given (or has a default).
void require(const po::variables_map& vm, const char* option);

// Progress with count and ETA: on a terminal one line redrawn; in a log (stderr not a terminal)
// a line when a stage starts and one every $MIEN_PROGRESS_SECONDS (5 by default) with count,
// elapsed time and ETA; silent when quiet.
class Progress {
 public:
  Progress(std::string tool, bool quiet);
  void operator()(const std::string& stage, int done, int total);
  void message(const std::string& line) const;

 private:
  std::string tool_;
  bool quiet_;
  bool tty_;
  std::chrono::duration<double> log_interval_;
  std::string finished_stage_;  // the stage whose last line was printed
  std::string stage_;
  std::chrono::steady_clock::time_point stage_start_;
  std::chrono::steady_clock::time_point last_print_;
};

// The shipped model folder: $MIEN_MODELS_DIR, else shipped_root()/models (an installation's
// share/mien/models, or the source tree's models/).
std::string models_dir();
std::string default_asm_model();
std::string default_fap_table();

// The files a run reads, indexed once by device and inode, so that checking each of many outputs
// against all of them costs one stat (a batch of n images was n x n checks).
class InputFiles {
 public:
  explicit InputFiles(const std::vector<std::string>& inputs);
  // Throws UsageError if `output` is the same file as one of the inputs.
  void check(const std::string& output) const;

 private:
  std::map<std::pair<unsigned long long, unsigned long long>, std::string> by_inode_;
};

// Throws UsageError naming both when two of `inputs` have one file stem (their outputs, named by
// the stem, would be one file or folder).
void check_unique_stems(const std::vector<std::string>& inputs);

// Throws UsageError if `output` is the same file as any of `inputs`.
void check_not_input(const std::string& output, const std::vector<std::string>& inputs);
// Creates the folder (and parents); throws IoError naming it if that fails or it is not writable.
void ensure_output_dir(const std::string& dir);
// Throws IoError naming the file unless its folder exists and is writable and it is not a folder:
// checked before the work, so that a long run does not fail at its very end.
void check_output_file(const std::string& path);

std::string version_string(const std::string& tool);

}  // namespace mien::cli
