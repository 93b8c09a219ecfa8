#include "mien/core/yaml_file.hpp"

#include <filesystem>
// after Eigen
#include <opencv2/core/eigen.hpp>

#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/yaml_syntax.hpp"

namespace fs = std::filesystem;

namespace mien {

void write_yaml_atomically(const std::string& path,
                           const std::function<void(cv::FileStorage&)>& write, bool binary) {
  write_atomically(path, [&](const std::string& tmp) {
    // FileStorage picks the format from the name: keep the .yml suffix on the temporary file.
    const std::string yml = tmp + ".yml";
    {
      cv::FileStorage out(yml, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML |
                                   (binary ? cv::FileStorage::BASE64 : 0));
      if (!out.isOpened()) throw IoError(path + ": cannot write");
      try {
        write(out);
      } catch (...) {
        out.release();
        std::error_code ec;
        fs::remove(yml, ec);
        throw;
      }
      out.release();
    }
    std::error_code ec;
    fs::rename(yml, tmp, ec);
    if (ec) throw IoError(path + ": cannot write: " + ec.message());
  });
}

void write_matrix(cv::FileStorage& fs, const std::string& key, const Eigen::MatrixXd& e,
                  bool as_float) {
  cv::Mat m;
  cv::eigen2cv(e, m);
  if (as_float) m.convertTo(m, CV_32F);
  fs << key << m;
}

int open_versioned(cv::FileStorage& in, const std::string& path, const std::string& what,
                   const std::string& format, int max_version) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(path + ": cannot open " + what + ": no such file");
  if (fs::is_directory(path, ec))
    throw IoError(path + ": cannot open " + what + ": it is a folder");
  check_yaml_syntax(path);  // before OpenCV's parser, which can loop on hostile input
  try {
    in.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception&) {
    throw FormatError(path + ": not a mien " + what + " (unreadable or truncated YAML)");
  }
  if (!in.isOpened()) throw FormatError(path + ": not a mien " + what + " (unreadable YAML)");
  const cv::FileNode fmt = in.root()["format"];
  if (fmt.empty() || !fmt.isString())
    throw FormatError(path + ": not a mien " + what + " (no 'format' key)");
  if (fmt.string() != format) {
    throw FormatError(path + ": format is '" + fmt.string() + "', expected '" + format + "'");
  }
  const int version = YamlReader(in.root(), path).integer("format_version");
  if (version > max_version || version < 1) {
    throw FormatError(path + ": format_version " + std::to_string(version) +
                      " is not one this build reads (1.." + std::to_string(max_version) + ")");
  }
  return version;
}

cv::FileNode YamlReader::node(const std::string& key) const {
  cv::FileNode n = root_;
  std::string rest = key;
  while (true) {
    const auto dot = rest.find('.');
    n = n[rest.substr(0, dot)];
    if (n.empty()) throw FormatError(path_ + ": missing key '" + key + "'");
    if (dot == std::string::npos) return n;
    rest = rest.substr(dot + 1);
  }
}

std::string YamlReader::str(const std::string& key) const {
  const cv::FileNode n = node(key);
  if (!n.isString()) throw FormatError(path_ + ": key '" + key + "' must be a string");
  return n.string();
}

int YamlReader::integer(const std::string& key) const {
  const cv::FileNode n = node(key);
  if (!n.isInt()) throw FormatError(path_ + ": key '" + key + "' must be an integer");
  return static_cast<int>(n);
}

double YamlReader::real(const std::string& key) const {
  const cv::FileNode n = node(key);
  if (!n.isReal() && !n.isInt()) throw FormatError(path_ + ": key '" + key + "' must be a number");
  return static_cast<double>(n);
}

Eigen::MatrixXd YamlReader::matrix(const std::string& key, int rows, int cols) const {
  // OpenCV allocates the declared rows x cols before it reads the data, and takes a size that is
  // not a number for 2^31 - 1 (a 32 GB allocation found by fuzzing): the declared size must be
  // whole numbers that the file's data can fill.
  const cv::FileNode n = node(key);
  if (!n.isMap() || !n["rows"].isInt() || !n["cols"].isInt() || !n["data"].isSeq())
    throw FormatError(path_ + ": key '" + key + "' is not a matrix");
  const long long declared_rows = int(n["rows"]), declared_cols = int(n["cols"]);
  if (declared_rows < 0 || declared_cols < 0 ||
      declared_rows * declared_cols > (long long)n["data"].size())
    throw FormatError(path_ + ": key '" + key + "' declares " + std::to_string(declared_rows) +
                      "x" + std::to_string(declared_cols) + " values but holds " +
                      std::to_string(n["data"].size()));
  cv::Mat m;
  try {
    n >> m;
  } catch (const cv::Exception&) {
    throw FormatError(path_ + ": key '" + key + "' is not a matrix");
  }
  if (m.empty()) throw FormatError(path_ + ": key '" + key + "' is not a matrix");
  if ((rows >= 0 && m.rows != rows) || (cols >= 0 && m.cols != cols)) {
    throw FormatError(path_ + ": key '" + key + "' is " + std::to_string(m.rows) + "x" +
                      std::to_string(m.cols) + ", expected " + std::to_string(rows) + "x" +
                      std::to_string(cols));
  }
  Eigen::MatrixXd e;
  cv::Mat d;
  m.convertTo(d, CV_64F);
  cv::cv2eigen(d, e);
  if (!e.allFinite()) throw FormatError(path_ + ": key '" + key + "' has non-finite values");
  return e;
}

std::vector<std::string> YamlReader::strings(const std::string& key, int expected_size) const {
  const cv::FileNode n = node(key);
  if (!n.isSeq()) throw FormatError(path_ + ": key '" + key + "' must be a list");
  std::vector<std::string> out;
  for (const auto& item : n) {
    if (!item.isString()) throw FormatError(path_ + ": key '" + key + "' must hold strings");
    out.push_back(item.string());
  }
  if (expected_size >= 0 && int(out.size()) != expected_size) {
    throw FormatError(path_ + ": key '" + key + "' has " + std::to_string(out.size()) +
                      " entries, expected " + std::to_string(expected_size));
  }
  return out;
}

}  // namespace mien
