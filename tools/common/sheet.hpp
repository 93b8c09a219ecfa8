// Contact sheets laid out as the paper's Figure 4: one column per expression (neutral first),
// photos in the top row and portraits in the bottom row, each column labelled.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mien/portrait/pipeline.hpp"

namespace mien::cli {

struct SheetColumn {
  std::string label;
  cv::Mat photo, portrait;  // portrait may be empty (then the sheet has one row)
};

// Every tile is scaled to `tile_height` pixels high.
cv::Mat figure4_sheet(const std::vector<SheetColumn>& columns, int tile_height = 320);

// The sheet of one photo's pipeline result: every frame cropped to the face (portrait::face_crop),
// photos above portraits (without portraits when the result has none).
cv::Mat figure4_sheet(const portrait::PipelineResult& result);

// The sheet scaled to `width` pixels wide (0: as it is), for a paper or a README.
cv::Mat figure_at_width(const cv::Mat& sheet, int width);

}  // namespace mien::cli
