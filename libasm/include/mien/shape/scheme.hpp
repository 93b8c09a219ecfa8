// A landmark scheme: everything the toolkit needs to know about one point order, as data
// (models/schemes/*.yml; docs/formats.md).
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace cv {
class FileStorage;
class FileNode;
}  // namespace cv

namespace mien::shape {

struct Contour {
  std::string name;
  std::vector<int> points;
  bool closed = false;
};

// A MPEG-4 face animation parameter unit (eq 5) measured on the neutral face:
// value = mean(to)[axis] - mean(from)[axis], or the distance between the two means.
struct FapuDefinition {
  std::string name;  // IRISDO, MWO, MNSO, ENSO, ESO
  std::string axis;  // "x", "y" or "distance"
  std::vector<int> from, to;
};

// A row of the paper's Table 1: points moved together, their unit and their axis.
struct FapGroup {
  int id = 0;
  std::string name;
  std::vector<int> points;
  std::string fapu;
  std::string axis;  // "x" or "y"
};

struct Scheme {
  std::string name;
  std::string description;
  int n_points = 0;
  std::vector<int> mirror;  // mirror[i]: the point i becomes in a horizontally flipped image
  std::vector<Contour> contours;
  std::map<std::string, std::vector<int>> regions;  // for per-region errors
  // Point subsets an evaluation can be restricted to (iBUG's "51": without the jaw; "49": also
  // without the inner mouth corners); optional, key `subsets`.
  std::map<std::string, std::vector<int>> subsets;
  std::vector<int> outer_eye_corners;  // NME reference "corners" (2 points)
  std::vector<std::vector<int>> eyes;  // NME reference "pupils": eye centres
  std::vector<int> rigid_points;       // little moved by expressions
  std::vector<FapuDefinition> fapu;
  std::vector<FapGroup> fap_groups;

  // Throws FormatError naming `source` if sizes, indices or the mirror map are inconsistent.
  void validate(const std::string& source) const;
  const FapuDefinition& fapu_named(const std::string& name) const;
};

// The scheme of the shipped models and of the data (iBUG / 300-W 68-point order).
inline constexpr const char* kDefaultScheme = "ibug68";

// Reads a scheme file (cv::FileStorage YAML with `format: mien.scheme`).
Scheme load_scheme(const std::string& path);
// Looks a scheme up by name in $MIEN_SCHEME_DIR, then the shipped models/schemes folder; a path
// to a .yml file is loaded as it is.
Scheme find_scheme(const std::string& name_or_path);
// The folder of the shipped schemes.
std::string shipped_scheme_dir();

// Embedding a scheme in another file (models carry their scheme so that they are self-contained).
void write_scheme(cv::FileStorage& fs, const Scheme& s);
Scheme read_scheme(const cv::FileNode& node, const std::string& source);

}  // namespace mien::shape
