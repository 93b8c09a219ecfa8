// Contact sheets laid out as the paper's Figure 4: one column per expression (neutral first),
// photos in the top row and portraits in the bottom row, each column labelled.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace mien::cli {

struct SheetColumn {
  std::string label;
  cv::Mat photo, portrait;  // portrait may be empty (then the sheet has one row)
};

// Every tile is scaled to `tile_height` pixels high.
cv::Mat figure4_sheet(const std::vector<SheetColumn>& columns, int tile_height = 320);

}  // namespace mien::cli
