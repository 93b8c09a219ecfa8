#include "mien/core/text_lines.hpp"

#include <filesystem>
#include <fstream>

#include "mien/core/error.hpp"

namespace fs = std::filesystem;

namespace mien {

std::string trim(const std::string& s, const char* strip) {
  const auto b = s.find_first_not_of(strip);
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(strip);
  return s.substr(b, e - b + 1);
}

std::vector<TextLine> read_text_lines(const std::string& path, Comments comments) {
  std::ifstream in(path);
  if (!in) {
    std::error_code ec;
    throw IoError(
        path + ": cannot open: " + (fs::exists(path, ec) ? "permission denied" : "no such file"));
  }
  std::vector<TextLine> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::string t = trim(line);
    if (t.empty() || (comments == Comments::kSkip && t[0] == '#')) continue;
    out.push_back({number, std::move(t)});
  }
  return out;
}

void throw_at_line(const std::string& path, int line, const std::string& why) {
  throw FormatError(path + ":" + std::to_string(line) + ": " + why);
}

std::string resolve_path(const std::string& base_dir, const std::string& p) {
  if (p.empty()) return p;
  const fs::path q(p);
  return q.is_absolute() ? q.string() : (fs::path(base_dir) / q).lexically_normal().string();
}

std::string parent_dir(const std::string& path) { return fs::path(path).parent_path().string(); }

}  // namespace mien
