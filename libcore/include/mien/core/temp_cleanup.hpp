// Temporary files and staging folders that a run interrupted by SIGINT, SIGTERM or SIGHUP (Ctrl-C,
// a cluster's time limit) removes before it ends, so that nothing half-written is left behind.
// Only SIGKILL leaves them; their names then say which tool and process made them.
// Thread-safety: TemporaryPath may be made and destroyed from any number of threads; the registry
// is a fixed table of slots claimed with atomics, which the signal handler reads without locks.
#pragma once

#include <string>

namespace mien {

// Installs the handler (once per process; later calls do nothing). It removes every registered
// path, a folder with the files in it, then ends the process by the same signal. Libraries never
// call this: the tools do, a program that embeds mien decides for itself.
void remove_temporaries_on_signal();

// Registers `path` while it lives. A registry that is full (256 paths at once) registers nothing:
// the path then survives a signal, as it would without the handler.
class TemporaryPath {
 public:
  enum class Kind { kFile, kFolder };
  TemporaryPath(const std::string& path, Kind kind);
  ~TemporaryPath();
  TemporaryPath(const TemporaryPath&) = delete;
  TemporaryPath& operator=(const TemporaryPath&) = delete;

 private:
  int slot_;
};

// The program's short name, for temporary names that say whose they are ("mien" if unknown).
std::string program_name();

}  // namespace mien
