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
      throw FormatError(
          image +
          ": not a JAFFE name (SUBJECT.EXPRn.NUMBER with the subject in letters and a "
          "two-letter code, e.g. KA.AN1.39.tiff); name other sets with --pattern "
          "'{subject}_{expression}' or list them in a CSV manifest "
          "(image,subject,expression[,landmarks]; docs/cli.md)");
    }
    out.push_back({image, m[1].str(), normalise_expression(m[2].str()), ""});
  }
  return out;
}

std::vector<ExpressionSample> read_by_pattern(const fs::path& dir, const NamePattern& pattern) {
  std::vector<ExpressionSample> out;
  for (const auto& image : sorted_images(dir)) {
    std::string subject, expression;
    if (!pattern.match(fs::path(image).stem().string(), subject, expression))
      throw FormatError(image + ": its name does not match the pattern '" + pattern.text + "'");
    out.push_back({image, subject, normalise_expression(expression), ""});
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

bool NamePattern::match(const std::string& stem, std::string& subject,
                        std::string& expression) const {
  std::smatch m;
  if (subject_group == 0 || !std::regex_match(stem, m, regex)) return false;
  subject = m[subject_group].str();
  expression = m[expression_group].str();
  return true;
}

NamePattern compile_name_pattern(const std::string& pattern) {
  const std::string what = "name pattern '" + pattern + "': ";
  NamePattern compiled;
  compiled.text = pattern;
  std::string regex;
  int subjects = 0, expressions = 0, group = 0;
  bool last_was_placeholder = false;
  for (size_t i = 0; i < pattern.size();) {
    if (pattern[i] == '}') throw InvalidArgument(what + "a '}' without its '{'");
    if (pattern[i] != '{') {
      static const std::string special = R"(\^$.|?*+()[]{})";
      if (special.find(pattern[i]) != std::string::npos) regex += '\\';
      regex += pattern[i++];
      last_was_placeholder = false;
      continue;
    }
    const size_t close = pattern.find('}', i);
    if (close == std::string::npos) throw InvalidArgument(what + "a '{' without its '}'");
    const std::string name = pattern.substr(i + 1, close - i - 1);
    if (name != "subject" && name != "expression" && name != "*")
      throw InvalidArgument(what + "unknown placeholder {" + name +
                            "} (known: {subject}, {expression}, {*})");
    if (last_was_placeholder)
      throw InvalidArgument(what + "two placeholders side by side: put text between them");
    subjects += name == "subject";
    expressions += name == "expression";
    ++group;
    if (name == "subject") compiled.subject_group = group;
    if (name == "expression") compiled.expression_group = group;
    regex += name == "*" ? "(.*?)" : "(.+?)";  // the shortest text that lets the stem match
    last_was_placeholder = true;
    i = close + 1;
  }
  if (subjects != 1 || expressions != 1)
    throw InvalidArgument(what + "needs {subject} and {expression}, each once");
  compiled.regex = std::regex(regex);
  return compiled;
}

std::vector<ExpressionSample> read_expression_set(const std::string& path, SetLayout layout,
                                                  const std::string& pattern) {
  if (layout == SetLayout::kAuto)
    layout = pattern.empty() ? detect_layout(path) : SetLayout::kPattern;
  if (layout == SetLayout::kPattern && pattern.empty())
    throw InvalidArgument(path + ": the pattern layout needs a name pattern (--pattern)");
  if (layout != SetLayout::kPattern && !pattern.empty())
    throw InvalidArgument(path + ": a name pattern is for the pattern layout, not " +
                          std::string(to_string(layout)));
  const NamePattern compiled =
      layout == SetLayout::kPattern ? compile_name_pattern(pattern) : NamePattern{};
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
    case SetLayout::kPattern:
      out = read_by_pattern(path, compiled);
      break;
    default:
      out = read_manifest(path);
      break;
  }
  if (out.empty()) throw InvalidArgument(path + ": the expression set holds no images");
  return out;
}

}  // namespace mien::fap
