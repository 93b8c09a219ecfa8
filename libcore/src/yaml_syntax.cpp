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
    if (end) return;
  }
}

}  // namespace mien
