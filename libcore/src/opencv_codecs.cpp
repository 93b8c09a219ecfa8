// OpenCV's imgcodecs for the formats libcore does not decode itself (BMP, TIFF, WebP, PNM, ...),
// through the module libmien_opencv_codecs, opened the first time such a file is read.
#include <dlfcn.h>

#include <filesystem>

#include "codecs.hpp"
#include "mien/core/image_codecs.hpp"

namespace mien {
namespace {

using DecodeFunction = bool (*)(const unsigned char*, std::size_t, int, cv::Mat*);

constexpr const char* kModuleName = "libmien_opencv_codecs.so";

struct Module {
  DecodeFunction decode = nullptr;
  std::string problem;
};

const Module& module() {
  static const Module m = [] {
    Module found;
    const std::string path = opencv_codecs_module_path();
    if (path.empty()) {
      found.problem = std::string("OpenCV's codecs (") + kModuleName +
                      ") are not installed beside libmien_core";
      return found;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // kept open for the process
    if (handle == nullptr) {
      found.problem = std::string("cannot load OpenCV's codecs: ") + dlerror();
      return found;
    }
    found.decode = reinterpret_cast<DecodeFunction>(dlsym(handle, "mien_opencv_decode"));
    if (found.decode == nullptr) found.problem = path + " has no mien_opencv_decode";
    return found;
  }();
  return m;
}

}  // namespace

std::string opencv_codecs_module_path() {
  namespace fs = std::filesystem;
  std::error_code ec;
  Dl_info self{};
  if (dladdr(reinterpret_cast<void*>(&opencv_codecs_module_path), &self) != 0 &&
      self.dli_fname != nullptr) {
    const fs::path beside = fs::path(self.dli_fname).parent_path() / kModuleName;
    if (fs::exists(beside, ec)) return beside.string();
  }
#ifdef MIEN_CODECS_MODULE_BUILT
  if (fs::exists(MIEN_CODECS_MODULE_BUILT, ec)) return MIEN_CODECS_MODULE_BUILT;
#endif
  return {};
}

namespace detail {

Decoded decode_with_opencv(const std::uint8_t* data, std::size_t size, int flags) {
  Decoded d;
  const Module& m = module();
  if (m.decode == nullptr) {
    d.error = m.problem;
    return d;
  }
  if (!m.decode(data, size, flags, &d.image)) d.error = "unknown format or damaged";
  return d;
}

}  // namespace detail
}  // namespace mien
