// Landmark files: 300-W .pts, dlib imglab XML and plain list files (docs/formats.md).
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mien/shape/shape.hpp"

namespace mien::shape {

// Reads a 300-W .pts file, with or without its `version / n_points / { }` header. Coordinates on
// disk are 1-based; the returned shape is 0-based. Throws FormatError naming the file and line for
// a malformed file, a count that disagrees with n_points, or a non-finite coordinate; when
// `expected_points` > 0 a different count is an error too.
Shape read_pts(const std::string& path, int expected_points = 0);

// Writes the shape as 300-W .pts (with header, 1-based). Atomic: written to a temporary file and
// renamed into place.
void write_pts(const std::string& path, const Shape& shape);

// One image of an imglab dataset: the boxes and, per box, its parts (empty shape if none).
struct ImglabBox {
  cv::Rect2d box;
  Shape parts;  // 0-based, part i at row i; missing parts are NaN
  bool ignore = false;
};
struct ImglabImage {
  std::string file;  // as written in the XML (relative to the XML's folder unless absolute)
  std::vector<ImglabBox> boxes;
};
// Reads dlib's imglab XML (<dataset><images><image file=..><box top left width height><part
// name x y/>). Part names are their 0-based index. Coordinates are dlib's (0-based pixels).
std::vector<ImglabImage> read_imglab(const std::string& path);
void write_imglab(const std::string& path, const std::vector<ImglabImage>& images,
                  const std::string& name = "mien dataset");

// One training or evaluation item: an image and, optionally, its landmarks file.
struct ListEntry {
  std::string image;
  std::string landmarks;       // a .pts path; empty: none given
  std::optional<Shape> shape;  // landmarks given inline (imglab XML)
  std::string name;            // the name of its outputs; empty: the image's file stem
};
// The name an entry's outputs (predictions, reports) take: `name`, else the image's file stem.
std::string entry_name(const ListEntry& e);
// Reads a list file: one image path per line, optionally followed by a landmarks path; blank lines
// and lines starting with '#' are skipped; relative paths are taken from the list's folder.
std::vector<ListEntry> read_list(const std::string& path);
// Every image in `dir` (jpg, jpeg, png, bmp, ppm, pgm, tif, tiff) with its same-stem .pts when
// present, sorted by file name.
std::vector<ListEntry> scan_image_dir(const std::string& dir);
// A DIR, a list file or an imglab .xml, whichever `path` is. An imglab image gives one entry per
// box that has parts and is not ignored, its parts inline; an image with several such boxes
// names them <stem>_<k> (k = 0, 1, ... in the file's order); one without any, one entry without
// landmarks.
std::vector<ListEntry> read_dataset(const std::string& path);

// The landmarks of one entry: inline, its .pts, or the same-stem .pts beside the image; nullopt
// when it has none. Throws FormatError for a bad file.
std::optional<Shape> load_landmarks(const ListEntry& e, int expected_points = 0);

bool is_image_path(const std::string& path);
std::string file_stem(const std::string& path);

}  // namespace mien::shape
