// The shipped models and demo faces, loaded once per test program.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "mien/fap/fap_table.hpp"
#include "mien/shape/asm_model.hpp"
#include "mien/shape/scheme.hpp"

namespace mien::test {

// The source tree (models/, data/samples/, docs/).
std::string source_dir();
const shape::AsmModel& shipped_model();  // models/asm_helen68.yml
const fap::FapTable& shipped_table();    // models/fap_default.yml
const shape::Scheme& ibug68_scheme();    // models/schemes: the data's point order
// data/samples/<name>, 8-bit BGR (or grey with cv::IMREAD_GRAYSCALE).
cv::Mat sample_photo(const std::string& name, int flags);

}  // namespace mien::test
