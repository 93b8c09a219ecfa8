// The FAP table file (docs/formats.md, `format: mien.fap_table`). Thread-safety: pure functions.
#pragma once

#include <string>

#include "mien/fap/fap_table.hpp"

namespace mien::fap {

constexpr int kFapTableFormatVersion = 2;  // 2: adds the optional textures
void save_fap_table(const std::string& path, const FapTable& table);
// Throws IoError/FormatError naming the file and the key for a missing, foreign, newer, truncated
// or inconsistent file.
FapTable load_fap_table(const std::string& path);

}  // namespace mien::fap
