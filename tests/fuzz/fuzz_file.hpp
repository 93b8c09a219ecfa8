// The libFuzzer harnesses' one helper. The readers take paths, so each input is written to a
// file of this process first; a project error (InvalidArgument, FormatError, IoError) is the
// expected answer to a bad file, and anything else (a foreign exception, a crash, a leak, a hang,
// an allocation beyond -rss_limit_mb) is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "mien/core/error.hpp"

namespace mien::fuzz {

template <class Read>
int read_file(const uint8_t* data, size_t size, const std::string& extension, Read read) {
  // One file per process, removed when it ends (runs that stop at a finding keep it).
  struct InputFile {
    std::string path;
    ~InputFile() { std::remove(path.c_str()); }
  };
  static const InputFile file{"/tmp/mien_fuzz_" + std::to_string(::getpid()) + "_input" +
                              extension};
  const std::string& path = file.path;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    read(path);
  } catch (const InvalidArgument&) {
  } catch (const FormatError&) {
  } catch (const IoError&) {
  }
  return 0;
}

}  // namespace mien::fuzz
