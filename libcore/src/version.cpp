#include "mien/core/version.hpp"

namespace mien {

// MIEN_VERSION and MIEN_GIT_COMMIT come from CMakeLists.txt (set again at every configure).
const char* version() { return MIEN_VERSION; }
const char* git_commit() { return MIEN_GIT_COMMIT; }
std::string version_line(const std::string& tool) {
  return tool + " " + version() + " (git " + git_commit() + ")";
}

}  // namespace mien
