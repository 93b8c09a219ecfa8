// Reading the line-oriented files of the toolkit (list files, manifests, .pts): one reader that
// trims, skips what is not content, keeps line numbers for messages and resolves relative paths.
// Thread-safety: pure functions.
#pragma once

#include <string>
#include <vector>

namespace mien {

// `s` without leading and trailing characters of `strip`.
std::string trim(const std::string& s, const char* strip = " \t\r\n");

struct TextLine {
  int number = 0;    // 1-based, for messages
  std::string text;  // trimmed
};

enum class Comments { kKeep, kSkip };  // kSkip: lines starting with '#' are not content

// The non-blank lines of `path`, trimmed. Throws IoError "<path>: cannot open: <reason>".
std::vector<TextLine> read_text_lines(const std::string& path, Comments comments);

// Throws FormatError "<path>:<line>: <why>".
[[noreturn]] void throw_at_line(const std::string& path, int line, const std::string& why);

// `p` taken from `base_dir` unless it is absolute (or empty), normalised lexically.
std::string resolve_path(const std::string& base_dir, const std::string& p);

// The folder of a file path ("" for a bare name).
std::string parent_dir(const std::string& path);

}  // namespace mien
