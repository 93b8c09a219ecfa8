// The parts of a sharded warp evaluation (mien-eval warp --shard K/N, then --merge): a part folder
// keeps its cases with every figure at full precision and the contact-sheet crops of its first
// rows, so that the merged outputs are those of one run, byte for byte (docs/cli.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../common/shard.hpp"
#include "mien/fap/warp_evaluation.hpp"

namespace mien::cli {

struct WarpPart {
  nlohmann::json header;  // the run's report header (mode, rule, sets...), the same in every part
  Shard shard;
  int sheet_rows = 0;  // the rows whose crops the part kept
  std::vector<fap::ScoredCase> scored;
};

// Writes DIR/part.json and DIR/crops/ (the crops of the part's first `part.sheet_rows` rows).
void save_warp_part(const std::string& dir, const WarpPart& part,
                    const std::vector<std::vector<const fap::ScoredCase*>>& sheet_rows);

// Reads a part folder; throws IoError or FormatError naming the file.
WarpPart load_warp_part(const std::string& dir);

// The cases of all parts in the order of one run. Throws FormatError naming the part folder if
// the parts are not all N parts of one run, each once, or keep fewer sheet rows than `sheet_rows`.
std::vector<fap::ScoredCase> merge_warp_parts(const std::vector<WarpPart>& parts,
                                              const std::vector<std::string>& dirs, int sheet_rows,
                                              nlohmann::json& header);

}  // namespace mien::cli
