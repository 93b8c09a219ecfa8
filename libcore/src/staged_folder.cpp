#include "mien/core/staged_folder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "mien/core/error.hpp"

namespace fs = std::filesystem;

namespace mien {
namespace {

std::string hidden_sibling(const std::string& path, const char* suffix) {
  const fs::path p(path);
  const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  return (parent / ("." + p.filename().string() + "." + program_name() + "." +
                    std::to_string(::getpid()) + suffix))
      .string();
}

void sync_folder(const std::string& folder, const std::string& what) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) throw IoError(what + ": cannot write: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL) throw IoError(what + ": cannot write: " + std::strerror(err));
}

// Gives `from` the name `to`, an existing folder, in one step where the file system can swap two
// names; `from` then holds the earlier folder. False where it cannot (the caller moves it aside).
bool exchange_names(const std::string& from, const std::string& to) {
#ifdef RENAME_EXCHANGE
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_EXCHANGE) == 0) return true;
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
    throw IoError(to + ": cannot write: " + std::strerror(errno));
#endif
  return false;
}

}  // namespace

StagedFolder::StagedFolder(std::string path)
    : path_(std::move(path)),
      staging_(hidden_sibling(path_, ".staging")),
      removed_on_signal_(staging_, TemporaryPath::Kind::kFolder) {
  std::error_code ec;
  if (fs::exists(path_, ec) && !fs::is_directory(path_, ec))
    throw IoError(path_ + ": cannot write: it exists and is not a folder");
  fs::remove_all(staging_, ec);  // left by a killed process that had this one's number
  if (!fs::create_directory(staging_, ec) || ec) {
    throw IoError(path_ + ": cannot write: cannot make " + staging_ + ": " +
                  (ec ? ec.message() : std::string("it exists")));
  }
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

std::string StagedFolder::file(const std::string& name) const { return staging_ + "/" + name; }

void StagedFolder::commit() {
  sync_folder(staging_, path_);
  std::error_code ec;
  if (fs::is_directory(path_, ec)) {
    if (!exchange_names(staging_, path_)) {
      const std::string aside = hidden_sibling(path_, ".old");
      fs::remove_all(aside, ec);
      fs::rename(path_, aside, ec);
      if (ec) throw IoError(path_ + ": cannot write: " + ec.message());
      fs::rename(staging_, path_, ec);
      if (ec) throw IoError(path_ + ": cannot write: " + ec.message());
      fs::remove_all(aside, ec);
    }
    fs::remove_all(staging_, ec);  // the earlier run's folder, now under the staging name
  } else {
    fs::rename(staging_, path_, ec);
    if (ec) throw IoError(path_ + ": cannot write: " + ec.message());
  }
  committed_ = true;
  const fs::path parent = fs::path(path_).parent_path();
  sync_folder(parent.empty() ? "." : parent.string(), path_);
}

}  // namespace mien
