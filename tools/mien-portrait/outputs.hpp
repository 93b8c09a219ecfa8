// What mien-portrait writes for one input: <out>/<stem>/ with <name>.pts, <name>.png and
// <name>_portrait.png per frame, sheet.png and report.json, staged and renamed whole (docs/cli.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mien/portrait/pipeline.hpp"

namespace mien::portrait_tool {

using portrait::PipelineOptions;
using portrait::PipelineResult;

// The file names the run writes into each input's folder, for the given expressions.
// With `overlay`, also <frame>_landmarks.png.
std::vector<std::string> output_names(const std::vector<std::string>& expressions, bool stylize,
                                      bool overlay = false);

// Throws cli::UsageError unless the input's folder `dir` is absent or holds only files a run of
// mien-portrait writes (this run's names, or those the folder's report.json lists): the commit
// replaces the folder whole, and must not take a user's file with it.
void check_replaceable(const std::string& dir, const std::vector<std::string>& names);

// The input and where its landmarks came from, for report.json.
struct RunFacts {
  std::string input;
  std::string landmarks;
  nlohmann::json run;  // cli::report_header of the run
  // Where set (--overlay), each frame's photo with its landmarks drawn is written as well.
  const shape::Scheme* overlay_scheme = nullptr;
};

// Writes the frames, the sheet and report.json into a staging folder beside `dir`, then renames
// it onto `dir`. Throws StageError("sheet") before any file is written if the sheet cannot be
// made, IoError if writing fails (nothing is left then). Returns the milliseconds of writing.
double write_input_folder(const std::string& dir, const RunFacts& facts,
                          const PipelineResult& result, const PipelineOptions& options);

}  // namespace mien::portrait_tool
