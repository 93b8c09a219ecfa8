// Where the files mien ships (schemes, models) are found, in a build tree and in an installation
// alike. Thread-safety: pure functions (reading the environment and the file system only).
#pragma once

#include <string>

namespace mien {

// The folder that holds the shipped `models/` (with `models/schemes/`): the installation's
// share/mien, found relative to the mien library itself (or the program, when the libraries are
// linked statically), so that an installed tree can be moved; else the source tree this build
// came from. The MIEN_MODELS_DIR and MIEN_SCHEME_DIR variables override single folders (cli.hpp,
// scheme.hpp).
std::string shipped_root();

}  // namespace mien
