// A folder of outputs that appears whole or not at all: its files are written into a hidden
// staging folder beside it, which commit() renames onto the folder's name. A run that fails, is
// interrupted or is run twice never leaves a folder that mixes files of two runs or half of one.
// Thread-safety: one StagedFolder per folder; its files may be written from any number of threads.
#pragma once

#include <string>

#include "mien/core/temp_cleanup.hpp"

namespace mien {

class StagedFolder {
 public:
  // Creates `<parent>/.<name>.<program>.<pid>.staging`; the parent must exist. Throws IoError
  // naming `path` if the staging folder cannot be made or `path` exists and is not a folder.
  explicit StagedFolder(std::string path);
  // Removes the staging folder and what is in it, unless committed.
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  // Where a file of the folder is written before the commit: the staging folder's `name`.
  std::string file(const std::string& name) const;
  // The folder's own path, as given.
  const std::string& path() const { return path_; }
  // Syncs the staging folder and gives it the folder's name, replacing a folder of an earlier run
  // in one step (renameat2 RENAME_EXCHANGE; where the file system cannot, the earlier folder is
  // moved aside first), then removes the earlier one and syncs the parent. Throws IoError.
  void commit();

 private:
  std::string path_, staging_;
  TemporaryPath removed_on_signal_;
  bool committed_ = false;
};

}  // namespace mien
