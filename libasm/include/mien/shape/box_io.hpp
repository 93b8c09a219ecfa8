// Face boxes a user brings from their own detector (docs/formats.md, "Box files").
// Thread-safety: pure functions.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "mien/shape/detector.hpp"

namespace mien::shape {

// The boxes of every image a box file names, keyed by box_key(image path). Two layouts:
// - text: one box per line, `IMAGE X Y W H [ROLL]` (whitespace-separated; pixels, 0-based, the
//   box's top-left corner and size; ROLL in degrees, counter-clockwise on screen, default 0);
//   blank lines and lines starting with '#' are skipped; a relative IMAGE is taken from the
//   file's folder;
// - a dlib imglab .xml: every box of every image that is not marked ignore.
// An image may have several boxes (several lines); they keep the file's order. Throws FormatError
// naming the file and line for a malformed line, a size that is not positive or a number that is
// not finite.
std::map<std::string, std::vector<FaceBox>> read_boxes(const std::string& path);

// The key an image path is looked up by: absolute and lexically normal.
std::string box_key(const std::string& image_path);

}  // namespace mien::shape
