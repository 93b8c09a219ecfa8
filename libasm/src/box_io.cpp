// Box files: a user's own detector's boxes, as text lines or an imglab XML (docs/formats.md).
#include "mien/shape/box_io.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "mien/core/error.hpp"
#include "mien/core/text_lines.hpp"
#include "mien/shape/landmark_io.hpp"

namespace fs = std::filesystem;

namespace mien::shape {
namespace {

// A box far beyond any photo is an error, not a number to cast.
constexpr double kMaxCoordinate = 1e6;

FaceBox parse_box_fields(const std::string& path, int line, std::istringstream& fields) {
  double v[5] = {0, 0, 0, 0, 0};
  int n = 0;
  std::string token;
  while (fields >> token) {
    if (n == 5) throw_at_line(path, line, "expected 'IMAGE X Y W H [ROLL]': too many fields");
    try {
      size_t used = 0;
      v[n] = std::stod(token, &used);
      if (used != token.size()) throw std::invalid_argument(token);
    } catch (const std::exception&) {
      throw_at_line(path, line, "'" + token + "' is not a number");
    }
    if (!std::isfinite(v[n]) || std::abs(v[n]) > kMaxCoordinate)
      throw_at_line(path, line, "'" + token + "' is not a finite pixel value");
    ++n;
  }
  if (n < 4) throw_at_line(path, line, "expected 'IMAGE X Y W H [ROLL]'");
  if (!(v[2] > 0 && v[3] > 0)) throw_at_line(path, line, "the box's width and height must be > 0");
  if (std::abs(v[4]) > 180) throw_at_line(path, line, "ROLL must be within [-180, 180] degrees");
  return FaceBox(cv::Rect2d(v[0], v[1], v[2], v[3]), v[4]);
}

std::map<std::string, std::vector<FaceBox>> read_box_lines(const std::string& path) {
  const std::string base = parent_dir(path);
  std::map<std::string, std::vector<FaceBox>> out;
  for (const TextLine& line : read_text_lines(path, Comments::kSkip)) {
    std::istringstream fields(line.text);
    fields.imbue(std::locale::classic());
    std::string image;
    fields >> image;
    const FaceBox box = parse_box_fields(path, line.number, fields);
    out[box_key(resolve_path(base, image))].push_back(box);
  }
  return out;
}

}  // namespace

std::string box_key(const std::string& image_path) {
  return fs::absolute(image_path).lexically_normal().string();
}

std::map<std::string, std::vector<FaceBox>> read_boxes(const std::string& path) {
  if (fs::path(path).extension() != ".xml") return read_box_lines(path);
  const std::string base = parent_dir(path);
  std::map<std::string, std::vector<FaceBox>> out;
  for (const ImglabImage& im : read_imglab(path)) {
    std::vector<FaceBox>& boxes = out[box_key(resolve_path(base, im.file))];
    for (const ImglabBox& b : im.boxes) {
      if (b.ignore) continue;
      if (!(b.box.width > 0 && b.box.height > 0))
        throw FormatError(path + ": image '" + im.file + "': a box without a positive size");
      boxes.push_back(b.box);
    }
  }
  return out;
}

}  // namespace mien::shape
