#include "mien/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "mien/core/error.hpp"
#include "mien/core/temp_cleanup.hpp"

namespace fs = std::filesystem;

namespace mien {
namespace {

// fsync of a file or folder by path; a failure to sync is a failure to write.
void sync_path(const fs::path& p, int flags, const std::string& what) {
  const int fd = ::open(p.c_str(), flags);
  if (fd < 0) throw IoError(what + ": cannot write: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL) throw IoError(what + ": cannot write: " + std::strerror(err));
}

}  // namespace

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
  const fs::path target(path);
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw IoError(path + ": cannot write: folder " + dir.string() + " does not exist");
  }
  if (fs::is_directory(target, ec)) throw IoError(path + ": cannot write: it is a folder");
  std::random_device rd;
  const fs::path tmp =
      dir / ("." + target.filename().string() + "." + program_name() + "." +
             std::to_string(getpid()) + "_" + std::to_string(rd() % 1000000) + ".tmp");
  const TemporaryPath removed_on_signal(tmp.string(), TemporaryPath::Kind::kFile);
  try {
    write(tmp.string());
    if (!fs::exists(tmp, ec)) throw IoError(path + ": cannot write: nothing was written");
    // On disk before it takes the name: a crash then leaves the old file or the new, never a
    // truncated one.
    sync_path(tmp, O_RDONLY, path);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw IoError(path + ": cannot write: " + ec.message());
  }
  sync_path(dir, O_RDONLY | O_DIRECTORY, path);  // the rename itself
}

void write_text_atomically(const std::string& path, const std::string& content) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw IoError(path + ": cannot write: " + std::strerror(errno));
    out << content;
    out.flush();
    if (!out) throw IoError(path + ": cannot write: " + std::strerror(errno));
  });
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
}

}  // namespace mien
