#include "mien/core/shipped_files.hpp"

#include <dlfcn.h>

#include <filesystem>

namespace fs = std::filesystem;

namespace mien {
namespace {

// The file this code was loaded from: libmien_core.so, or the program linking it statically.
fs::path loaded_from() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&loaded_from), &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  const fs::path p = fs::canonical(info.dli_fname, ec);
  return ec ? fs::path() : p;
}

}  // namespace

std::string shipped_root() {
  static const std::string root = [] {
    const fs::path self = loaded_from();
    // MIEN_LIB_TO_SHARE and MIEN_BIN_TO_SHARE: share/mien relative to the installed library and
    // program folders (CMakeLists.txt computes them from GNUInstallDirs).
    for (const char* relative : {MIEN_LIB_TO_SHARE, MIEN_BIN_TO_SHARE}) {
      if (self.empty()) break;
      const fs::path candidate = (self.parent_path() / relative).lexically_normal();
      std::error_code ec;
      if (fs::is_directory(candidate / "models" / "schemes", ec)) return candidate.string();
    }
    return std::string(MIEN_SOURCE_DIR);
  }();
  return root;
}

}  // namespace mien
