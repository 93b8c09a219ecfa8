#include "mien/core/temp_cleanup.hpp"

#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <mutex>

namespace mien {
namespace {

constexpr int kSlots = 256;
constexpr std::size_t kPathBytes = 4096;

// A slot is free (0), being written (1) or holds a path (2). The handler reads only slots in
// state 2; a path is written before the slot becomes 2 and the slot is freed before it is reused.
struct Slot {
  std::atomic<int> state{0};
  bool folder = false;
  char path[kPathBytes] = {};
};
Slot g_slots[kSlots];

// Removes the files of a folder with system calls only (opendir and readdir may allocate, which a
// signal handler must not), then the folder. Staging folders hold files, no subfolders. The
// handler may run on any of the process's threads (OpenCV's workers too) while another one
// writes the next file into the folder: its rmdir then finds it not empty, and the folder was
// left (seen once in the reliability test, 2026-12-19). So the folder is emptied again until it
// goes or a bounded number of tries is spent.
constexpr int kFolderTries = 1000;

bool empty_and_remove_folder(const char* path) {
  const int fd = ::open(path, O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    alignas(8) static char buffer[8192];
    for (;;) {
      const long n = ::syscall(SYS_getdents64, fd, buffer, sizeof buffer);
      if (n <= 0) break;
      for (long at = 0; at < n;) {
        // struct linux_dirent64: inode (8), offset (8), record length (2), type (1), name.
        unsigned short length;
        std::memcpy(&length, buffer + at + 16, sizeof length);
        const char* name = buffer + at + 19;
        if (std::strcmp(name, ".") != 0 && std::strcmp(name, "..") != 0) ::unlinkat(fd, name, 0);
        at += length;
      }
    }
    ::close(fd);
  }
  return ::rmdir(path) == 0 || errno != ENOTEMPTY;
}

void remove_folder_in_handler(const char* path) {
  for (int i = 0; i < kFolderTries && !empty_and_remove_folder(path); ++i) {
  }
}

extern "C" void remove_temporaries_and_end(int sig) {
  for (Slot& s : g_slots)  // files first: a staged file may sit in a registered folder
    if (s.state.load() == 2 && !s.folder) ::unlink(s.path);
  for (Slot& s : g_slots)
    if (s.state.load() == 2 && s.folder) remove_folder_in_handler(s.path);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

void remove_temporaries_on_signal() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction action {};
    action.sa_handler = remove_temporaries_and_end;
    sigemptyset(&action.sa_mask);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      // A signal the caller chose to ignore (nohup) stays ignored.
      if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
      ::sigaction(sig, &action, nullptr);
    }
  });
}

TemporaryPath::TemporaryPath(const std::string& path, Kind kind) : slot_(-1) {
  if (path.size() >= kPathBytes) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].folder = kind == Kind::kFolder;
    g_slots[i].state.store(2);
    slot_ = i;
    return;
  }
}

TemporaryPath::~TemporaryPath() {
  if (slot_ >= 0) g_slots[slot_].state.store(0);
}

std::string program_name() {
#ifdef __GLIBC__
  return program_invocation_short_name;
#else
  return "mien";
#endif
}

}  // namespace mien
