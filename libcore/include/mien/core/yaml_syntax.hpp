// A YAML syntax check with libyaml before a file reaches OpenCV's FileStorage, whose parser can
// loop forever on a few hostile bytes (22 of them were found by fuzzing). libyaml's event parser
// always ends. Thread-safety: pure function.
#pragma once

#include <string>

namespace mien {

// Throws FormatError "<path>:<line>: not valid YAML: <libyaml's reason>" unless the file parses.
// OpenCV's first line (`%YAML:1.0`, not a YAML 1.1 directive) is read as a comment.
void check_yaml_syntax(const std::string& path);

}  // namespace mien
