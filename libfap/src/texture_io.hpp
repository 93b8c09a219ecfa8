// The textures section of the FAP table file (docs/formats.md). Private to libfap.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "mien/fap/texture.hpp"

namespace mien::fap::detail {

void write_textures(cv::FileStorage& fs, const TextureModel& textures);

// Throws FormatError naming `path` for a malformed section or a texture larger than the frame
// allows (so that a hostile file cannot make the reader allocate gigabytes).
TextureModel read_textures(const cv::FileNode& node, const std::string& path);

}  // namespace mien::fap::detail
