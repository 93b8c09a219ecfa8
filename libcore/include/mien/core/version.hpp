// The toolkit's version and the commit it was built from (`--version` of every tool).
#pragma once

#include <string>

namespace mien {

// "0.1.0": the project version of CMakeLists.txt.
const char* version();
// The abbreviated git commit of the source tree when it was configured ("unknown" outside git),
// with "-dirty" when it had uncommitted changes then.
const char* git_commit();
// "<tool> 0.1.0 (git 3e2f18a)".
std::string version_line(const std::string& tool);

}  // namespace mien
