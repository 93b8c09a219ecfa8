#include "mien/fap/expression_set.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "mien/core/error.hpp"
#include "mien/core/text_lines.hpp"
#include "mien/shape/landmark_io.hpp"

namespace fs = std::filesystem;

namespace mien::fap {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// CSV cells may be quoted.
std::string trim_cell(const std::string& s) { return trim(s, " \t\r\n\""); }

// The folder's images sorted by name (landmark_io's scan, without the .pts pairing).
std::vector<std::string> sorted_images(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : shape::scan_image_dir(dir.string())) out.push_back(e.image);
  return out;
}

std::vector<ExpressionSample> read_jaffe(const fs::path& dir) {
  // Subject letters, a dot, the expression code with its take number, a dot, the image number.
  static const std::regex name(R"(^([A-Za-z]+)\.([A-Za-z]{2})[0-9]*\.[0-9]+$)");
  std::vector<ExpressionSample> out;
  for (const auto& image : sorted_images(dir)) {
    const std::string stem = fs::path(image).stem().string();
    std::smatch m;
    if (!std::regex_match(stem, m, name)) {
      throw FormatError(image + ": not a JAFFE name (SUBJECT.EXPRn.NUMBER, e.g. KA.AN1.39.tiff)");
    }
    out.push_back({image, m[1].str(), normalise_expression(m[2].str()), ""});
  }
  return out;
}

std::vector<ExpressionSample> read_folders(const fs::path& dir) {
  std::vector<fs::path> subdirs;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) subdirs.push_back(e.path());
  std::sort(subdirs.begin(), subdirs.end());
  std::vector<ExpressionSample> out;
  for (const auto& sub : subdirs) {
    const std::string expression = normalise_expression(sub.filename().string());
    for (const auto& image : sorted_images(sub))
      out.push_back({image, fs::path(image).stem().string(), expression, ""});
  }
  return out;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(trim_cell(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

std::vector<ExpressionSample> read_manifest(const fs::path& csv) {
  const std::string path = csv.string(), base = parent_dir(path);
  std::vector<ExpressionSample> out;
  for (const TextLine& line : read_text_lines(path, Comments::kSkip)) {
    const auto cells = split_csv(line.text);
    if (out.empty() && lower(cells[0]) == "image") continue;  // the header row
    if (cells.size() < 3 || cells.size() > 4 || cells[0].empty() || cells[1].empty() ||
        cells[2].empty()) {
      throw_at_line(path, line.number, "expected image,subject,expression[,landmarks]");
    }
    out.push_back({resolve_path(base, cells[0]), cells[1], normalise_expression(cells[2]),
                   cells.size() == 4 ? resolve_path(base, cells[3]) : ""});
  }
  return out;
}

}  // namespace

std::string normalise_expression(const std::string& name) {
  static const std::map<std::string, std::string> synonyms = {
      {"ne", "neutral"},
      {"neutral", "neutral"},
      {"normal", "neutral"},
      {"ha", "happy"},
      {"happy", "happy"},
      {"smiling", "happy"},
      {"smile", "happy"},
      {"happiness", "happy"},
      {"joy", "happy"},
      {"sa", "sad"},
      {"sad", "sad"},
      {"sadness", "sad"},
      {"su", "surprised"},
      {"surprise", "surprised"},
      {"surprised", "surprised"},
      {"an", "angry"},
      {"angry", "angry"},
      {"anger", "angry"},
      {"di", "disgusted"},
      {"disgust", "disgusted"},
      {"disgusted", "disgusted"},
      {"fe", "fearful"},
      {"fear", "fearful"},
      {"fearful", "fearful"},
      {"afraid", "fearful"},
  };
  const std::string key = lower(trim_cell(name));
  const auto it = synonyms.find(key);
  return it == synonyms.end() ? key : it->second;
}

SetLayout detect_layout(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(path + ": cannot open expression set: no such file");
  if (!fs::is_directory(path, ec)) return SetLayout::kManifest;
  for (const auto& e : fs::directory_iterator(path))
    if (e.is_directory()) return SetLayout::kFolders;
  return SetLayout::kJaffe;
}

std::vector<ExpressionSample> read_expression_set(const std::string& path, SetLayout layout) {
  if (layout == SetLayout::kAuto) layout = detect_layout(path);
  std::error_code ec;
  const bool is_dir = fs::is_directory(path, ec);
  if (!fs::exists(path, ec)) throw IoError(path + ": cannot open expression set: no such file");
  if (layout == SetLayout::kManifest && is_dir)
    throw IoError(path + ": a manifest must be a CSV file, this is a folder");
  if (layout != SetLayout::kManifest && !is_dir)
    throw IoError(path + ": the " + std::string(to_string(layout)) + " layout needs a folder");
  std::vector<ExpressionSample> out;
  switch (layout) {
    case SetLayout::kJaffe:
      out = read_jaffe(path);
      break;
    case SetLayout::kFolders:
      out = read_folders(path);
      break;
    default:
      out = read_manifest(path);
      break;
  }
  if (out.empty()) throw InvalidArgument(path + ": the expression set holds no images");
  return out;
}

}  // namespace mien::fap
