// The record every JSON report of a tool begins with, so that a report explains itself: the tool,
// its version and commit, when it ran, the options it ran with (defaults included) and digests of
// the files and folders it read (docs/formats.md, "Report headers").
#pragma once

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mien::cli {

// {"tool", "version", "commit", "created", "options", "defaulted", "inputs"}. `input_options`
// names the options whose values are paths read by the tool: each given one gets a digest in
// "inputs" (path -> digest; null for a path that cannot be read). `left_out` names options that
// are not recorded: those that do not change a result (--out, --threads, --shard), so that the
// parts of a sharded run carry one header.
nlohmann::json report_header(const std::string& tool,
                             const boost::program_options::variables_map& vm,
                             const std::vector<std::string>& input_options,
                             const std::vector<std::string>& left_out = {});

// The options report_header leaves out by default beside the caller's: they change where and
// how fast, not what.
inline const std::vector<std::string> kUnrecordedOptions = {"out", "threads", "quiet", "shard",
                                                            "merge"};

// The digest of a file (FNV-1a of its bytes, 16 hex digits), or of a folder (of its files'
// relative names and sizes, sorted, as "listing:" + digest: contents are not read, so that a folder
// of photos costs nothing). Throws IoError when `path` cannot be read.
std::string path_digest(const std::string& path);

}  // namespace mien::cli
