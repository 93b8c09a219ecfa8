#include "mien/core/yaml_syntax.hpp"

#include <yaml.h>

#include <fstream>
#include <sstream>

#include "mien/core/error.hpp"

namespace mien {
namespace {

// libyaml's parser, released whatever happens.
struct Parser {
  yaml_parser_t p;
  Parser() { yaml_parser_initialize(&p); }
  ~Parser() { yaml_parser_delete(&p); }
};

// OpenCV's parser knows less than YAML: its files have the directive `%YAML:1.0` on the first
// line and `---` alone on a line. Past libyaml, a line `---%YAML:1.0` followed by `-` and `--`
// still made it loop forever (found by fuzzing); such lines are refused.
void check_opencv_subset(const std::string& path, const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    if (number > 1 && line[first] == '%') {
      throw FormatError(path + ":" + std::to_string(number) +
                        ": not valid here: a directive after the first line");
    }
    for (const char* marker : {"---", "..."}) {
      if (line.rfind(marker, 0) != 0) continue;
      // Alone, or followed by blanks and a comment.
      const auto rest = line.find_first_not_of(" \t\r", 3);
      const bool alone = rest == std::string::npos || (rest > 3 && line[rest] == '#');
      if (!alone) {
        throw FormatError(path + ":" + std::to_string(number) + ": not valid here: '" + marker +
                          "' followed by text");
      }
    }
  }
}

}  // namespace

void check_yaml_syntax(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open");
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  if (text.rfind("%YAML:", 0) == 0) text[0] = '#';  // OpenCV's header line
  Parser parser;
  yaml_parser_set_input_string(&parser.p, reinterpret_cast<const unsigned char*>(text.data()),
                               text.size());
  for (;;) {
    yaml_event_t event;
    if (!yaml_parser_parse(&parser.p, &event)) {
      const std::string why = parser.p.problem ? parser.p.problem : "unknown error";
      throw FormatError(path + ":" + std::to_string(parser.p.problem_mark.line + 1) +
                        ": not valid YAML: " + why);
    }
    const bool end = event.type == YAML_STREAM_END_EVENT;
    yaml_event_delete(&event);
    if (end) break;
  }
  check_opencv_subset(path, text);
}

}  // namespace mien
