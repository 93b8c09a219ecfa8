// List files, image folders and datasets of either (docs/formats.md).
#include <algorithm>
#include <filesystem>
#include <sstream>

#include "mien/core/error.hpp"
#include "mien/core/text_lines.hpp"
#include "mien/shape/landmark_io.hpp"

namespace fs = std::filesystem;

namespace mien::shape {

bool is_image_path(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  static const char* kExts[] = {".jpg", ".jpeg", ".png", ".bmp", ".ppm", ".pgm", ".tif", ".tiff"};
  return std::any_of(std::begin(kExts), std::end(kExts), [&](const char* e) { return ext == e; });
}

std::string file_stem(const std::string& path) { return fs::path(path).stem().string(); }

std::string entry_name(const ListEntry& e) { return e.name.empty() ? file_stem(e.image) : e.name; }

std::vector<ListEntry> read_list(const std::string& path) {
  const std::string base = parent_dir(path);
  std::vector<ListEntry> out;
  for (const TextLine& line : read_text_lines(path, Comments::kSkip)) {
    const std::string& t = line.text;
    std::istringstream fields(t);
    ListEntry e;
    std::string image, marks, extra;
    fields >> image >> marks >> extra;
    if (!extra.empty())
      throw_at_line(path, line.number, "expected 'image [landmarks]', got '" + t + "'");
    e.image = resolve_path(base, image);
    if (!marks.empty()) e.landmarks = resolve_path(base, marks);
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<ListEntry> scan_image_dir(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError(dir + ": not a folder");
  std::vector<ListEntry> out;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file() || !is_image_path(entry.path().string())) continue;
    ListEntry e;
    e.image = entry.path().string();
    fs::path pts = entry.path();
    pts.replace_extension(".pts");
    if (fs::exists(pts)) e.landmarks = pts.string();
    out.push_back(std::move(e));
  }
  if (ec) throw IoError(dir + ": cannot list: " + ec.message());
  std::sort(out.begin(), out.end(),
            [](const ListEntry& a, const ListEntry& b) { return a.image < b.image; });
  return out;
}

std::vector<ListEntry> read_dataset(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return scan_image_dir(path);
  if (!fs::exists(path, ec)) throw IoError(path + ": no such file or folder");
  if (fs::path(path).extension() == ".xml") {
    const std::string base = parent_dir(path);
    std::vector<ListEntry> out;
    for (const auto& im : read_imglab(path)) {
      const std::string image = resolve_path(base, im.file);
      std::vector<const ImglabBox*> faces;
      for (const auto& b : im.boxes)
        if (!b.ignore && !b.parts.empty()) faces.push_back(&b);
      if (faces.empty()) out.push_back({image, "", std::nullopt, ""});
      for (size_t k = 0; k < faces.size(); ++k) {
        const std::string name =
            faces.size() > 1 ? file_stem(image) + "_" + std::to_string(k) : std::string();
        out.push_back({image, "", faces[k]->parts, name});
      }
    }
    return out;
  }
  return read_list(path);
}

std::optional<Shape> load_landmarks(const ListEntry& e, int expected_points) {
  if (e.shape) {
    if (expected_points > 0 && e.shape->size() != expected_points) {
      throw FormatError(e.image + ": inline landmarks have " + std::to_string(e.shape->size()) +
                        " points, expected " + std::to_string(expected_points));
    }
    if (!e.shape->all_finite()) throw FormatError(e.image + ": inline landmarks are incomplete");
    return e.shape;
  }
  std::string pts = e.landmarks;
  if (pts.empty()) {
    fs::path p(e.image);
    p.replace_extension(".pts");
    if (!fs::exists(p)) return std::nullopt;
    pts = p.string();
  }
  return read_pts(pts, expected_points);
}

}  // namespace mien::shape
