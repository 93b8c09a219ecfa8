// Versioned, self-describing YAML files (models, tables; docs/formats.md): atomic writing, the
// format/version check on opening, and key access whose errors name the file and the key.
// Thread-safety: every call opens its own cv::FileStorage; a YamlReader is read-only and may be
// shared once made.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <new>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "mien/core/error.hpp"

namespace mien {

// Writes a YAML FileStorage to `path` atomically: `write` fills it; nothing is left behind on
// failure. `binary`: matrices as base64 (OpenCV's `!!binary`; read back the same way): a large
// file parses several times faster than as decimal text.
void write_yaml_atomically(const std::string& path,
                           const std::function<void(cv::FileStorage&)>& write, bool binary = false);

// Writes an Eigen matrix as a cv::Mat node (optionally as 32-bit floats).
void write_matrix(cv::FileStorage& fs, const std::string& key, const Eigen::MatrixXd& m,
                  bool as_float = false);

// Opens `path` for reading and checks `format: <format>` and 1 <= format_version <= max_version.
// `what` names the kind of file in messages ("model", "FAP table"). Throws IoError or
// FormatError naming the file. Returns the version read.
int open_versioned(cv::FileStorage& in, const std::string& path, const std::string& what,
                   const std::string& format, int max_version);

// Runs `read` (the reading of one file) and turns what OpenCV's FileNode throws on a malformed
// tree (cv::Exception: a key looked up in a list or a scalar, a matrix of the wrong shape) and
// what a declared size can make the library throw (std::length_error, std::bad_alloc) into a
// FormatError naming the file, so that no foreign text escapes a loader.
template <class Read>
auto read_with_file_errors(const std::string& path, const std::string& what, Read read)
    -> decltype(read()) {
  try {
    return read();
  } catch (const cv::Exception& e) {
    throw FormatError(path + ": not a valid " + what + " (" + e.err + ")");
  } catch (const std::length_error&) {
    throw FormatError(path + ": not a valid " + what + " (a size beyond what it can hold)");
  } catch (const std::bad_alloc&) {
    throw FormatError(path + ": not a valid " + what + " (a size beyond the memory)");
  }
}

// Key access on a FileNode; dotted keys ("a.b.c") descend. Errors name the file and the key.
class YamlReader {
 public:
  YamlReader(const cv::FileNode& root, std::string path) : root_(root), path_(std::move(path)) {}

  cv::FileNode node(const std::string& key) const;
  std::string str(const std::string& key) const;
  int integer(const std::string& key) const;
  double real(const std::string& key) const;
  // rows/cols < 0: any size.
  Eigen::MatrixXd matrix(const std::string& key, int rows, int cols) const;
  std::vector<std::string> strings(const std::string& key, int expected_size) const;
  const std::string& path() const { return path_; }

 private:
  cv::FileNode root_;
  std::string path_;
};

}  // namespace mien
