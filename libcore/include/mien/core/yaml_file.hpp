// Versioned, self-describing YAML files (models, tables; docs/formats.md): atomic writing, the
// format/version check on opening, and key access whose errors name the file and the key.
// Thread-safety: every call opens its own cv::FileStorage; a YamlReader is read-only and may be
// shared once made.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace mien {

// Writes a YAML FileStorage to `path` atomically: `write` fills it; nothing is left behind on
// failure.
void write_yaml_atomically(const std::string& path,
                           const std::function<void(cv::FileStorage&)>& write);

// Writes an Eigen matrix as a cv::Mat node (optionally as 32-bit floats).
void write_matrix(cv::FileStorage& fs, const std::string& key, const Eigen::MatrixXd& m,
                  bool as_float = false);

// Opens `path` for reading and checks `format: <format>` and 1 <= format_version <= max_version.
// `what` names the kind of file in messages ("model", "FAP table"). Throws IoError or
// FormatError naming the file. Returns the version read.
int open_versioned(cv::FileStorage& in, const std::string& path, const std::string& what,
                   const std::string& format, int max_version);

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
