// The part file of a sharded training run (docs/formats.md, "mien.train_part").
#include <opencv2/core.hpp>
#include <set>

#include "mien/core/error.hpp"
#include "mien/core/yaml_file.hpp"
#include "mien/shape/train_part.hpp"

namespace mien::shape {
namespace {

constexpr const char* kFormat = "mien.train_part";
constexpr int kVersion = 1;
// Limits a part file is held to (a hostile file cannot declare more).
constexpr int kMaxImages = 100000000;
constexpr int kMaxLength = 4096;

// Exact sums as rows of four limbs (exact_sum.hpp).
void write_sums(cv::FileStorage& fs, const std::string& key, const std::vector<ExactSum>& sums) {
  Eigen::MatrixXd m(sums.size(), 4);
  for (size_t i = 0; i < sums.size(); ++i) {
    const auto limbs = sums[i].limbs();
    for (int j = 0; j < 4; ++j) m(i, j) = limbs[j];
  }
  write_matrix(fs, key, m);
}

std::vector<ExactSum> read_sums(const YamlReader& r, const std::string& key, size_t n) {
  const Eigen::MatrixXd m = r.matrix(key, int(n), 4);
  std::vector<ExactSum> out(n);
  const std::string what = r.path() + ": key '" + key + "'";
  for (size_t i = 0; i < n; ++i)
    out[i] = ExactSum::from_limbs({m(i, 0), m(i, 1), m(i, 2), m(i, 3)}, what.c_str());
  return out;
}

int bounded(const YamlReader& r, const std::string& key, int lo, int hi) {
  const int v = r.integer(key);
  if (v < lo || v > hi)
    throw FormatError(r.path() + ": key '" + key + "' is " + std::to_string(v) + ", not in " +
                      std::to_string(lo) + ".." + std::to_string(hi));
  return v;
}

cv::FileNode sequence(const cv::FileNode& n, const std::string& path, const std::string& key) {
  if (!n.isSeq()) throw FormatError(path + ": key '" + key + "' must be a list");
  return n;
}

void write_part(cv::FileStorage& fs, const TrainingPart& p) {
  const TrainingSamples& s = p.samples;
  fs << "format" << kFormat << "format_version" << kVersion;
  fs << "part" << p.part << "parts" << p.parts << "n_listed" << p.n_listed << "list_digest"
     << p.list_digest << "options" << p.options << "scheme" << p.scheme;
  fs << "n_points" << s.profiles.points << "images_held" << s.n_listed;
  const std::set<std::string> missed_set(s.detector_missed.begin(), s.detector_missed.end());
  fs << "used"
     << "[";
  for (size_t i = 0; i < s.used.size(); ++i) {
    const TrainingSample& u = s.used[i];
    const bool missed = missed_set.count(u.image) > 0;
    fs << "{"
       << "at" << s.used_at[i] << "image" << u.image << "detector_missed" << int(missed);
    write_matrix(fs, "shape", u.shape.points());
    // The copies' shapes (the image's and, with mirroring, its flip's) stacked: copies x points
    // rows.
    Points copies(u.shapes_for_model.size() * u.shape.size(), 2);
    for (size_t c = 0; c < u.shapes_for_model.size(); ++c)
      copies.middleRows(c * u.shape.size(), u.shape.size()) = u.shapes_for_model[c].points();
    write_matrix(fs, "copies", copies);
    if (u.in_detector_box) write_matrix(fs, "in_detector_box", u.in_detector_box->points());
    if (u.in_fallback_box) write_matrix(fs, "in_fallback_box", u.in_fallback_box->points());
    fs << "}";
  }
  fs << "]";
  fs << "skipped"
     << "[";
  for (size_t i = 0; i < s.skipped.size(); ++i)
    fs << "{"
       << "at" << s.skipped_at[i] << "image" << s.skipped[i].image << "reason"
       << s.skipped[i].reason << "}";
  fs << "]";
  const ProfileStatistics& st = s.profiles;
  fs << "profiles"
     << "{"
     << "levels" << st.levels << "length" << st.length << "full" << int(st.full) << "count"
     << double(st.count);
  write_sums(fs, "sums", st.sums);
  write_sums(fs, "products", st.products);
  fs << "}";
}

TrainingSample read_used(const cv::FileNode& node, const std::string& path, int index, int n_points,
                         int n_listed, int& at, bool& missed) {
  const YamlReader r(node, path);
  const std::string key = "used[" + std::to_string(index) + "].";
  try {
    TrainingSample u;
    at = bounded(r, "at", 0, n_listed - 1);
    u.image = r.str("image");
    missed = bounded(r, "detector_missed", 0, 1) == 1;
    u.shape = Shape(Points(r.matrix("shape", n_points, 2)));
    const Eigen::MatrixXd copies = r.matrix("copies", -1, 2);
    if (copies.rows() != n_points && copies.rows() != 2 * n_points)
      throw FormatError(path + ": key 'copies' must hold 1 or 2 shapes");
    for (int c = 0; c < int(copies.rows()) / n_points; ++c)
      u.shapes_for_model.emplace_back(Points(copies.middleRows(c * n_points, n_points)));
    if (!node["in_detector_box"].empty())
      u.in_detector_box = Shape(Points(r.matrix("in_detector_box", n_points, 2)));
    if (!node["in_fallback_box"].empty())
      u.in_fallback_box = Shape(Points(r.matrix("in_fallback_box", n_points, 2)));
    return u;
  } catch (const FormatError& e) {
    throw FormatError(std::string(e.what()) + " (in " + key + ")");
  }
}

ProfileStatistics read_statistics(const YamlReader& r, int n_points, long long copies) {
  ProfileStatistics st;
  st.levels = bounded(r, "profiles.levels", 1, 6);
  st.points = n_points;
  st.length = bounded(r, "profiles.length", 1, kMaxLength);
  st.full = bounded(r, "profiles.full", 0, 1) == 1;
  const double count = r.real("profiles.count");
  if (count != double(copies))
    throw FormatError(r.path() + ": key 'profiles.count' is not the number of copies (" +
                      std::to_string(copies) + ")");
  st.count = copies;
  const size_t cells = size_t(st.levels) * n_points;
  st.sums = read_sums(r, "profiles.sums", cells * st.length);
  st.products = read_sums(r, "profiles.products", cells * st.n_products());
  return st;
}

TrainingPart read_part(const std::string& path) {
  cv::FileStorage in;
  open_versioned(in, path, "training part", kFormat, kVersion);
  const YamlReader r(in.root(), path);
  TrainingPart p;
  p.parts = bounded(r, "parts", 1, 100000);
  p.part = bounded(r, "part", 1, p.parts);
  p.n_listed = bounded(r, "n_listed", 1, kMaxImages);
  p.list_digest = r.str("list_digest");
  p.options = r.str("options");
  p.scheme = r.str("scheme");
  const int n_points = bounded(r, "n_points", 1, 10000);
  TrainingSamples& s = p.samples;
  s.n_listed = bounded(r, "images_held", 0, p.n_listed);
  const cv::FileNode used = sequence(r.node("used"), path, "used");
  const cv::FileNode skipped = sequence(r.node("skipped"), path, "skipped");
  if (int(used.size()) + int(skipped.size()) != s.n_listed)
    throw FormatError(path + ": 'used' and 'skipped' do not hold the " +
                      std::to_string(s.n_listed) + " images of the part");
  long long copies = 0;
  for (int i = 0; i < int(used.size()); ++i) {
    int at = 0;
    bool missed = false;
    s.used.push_back(read_used(used[i], path, i, n_points, p.n_listed, at, missed));
    s.used_at.push_back(at);
    if (missed) s.detector_missed.push_back(s.used.back().image);
    copies += (long long)(s.used.back().shapes_for_model.size());
  }
  for (int i = 0; i < int(skipped.size()); ++i) {
    const YamlReader k(skipped[i], path);
    s.skipped_at.push_back(bounded(k, "at", 0, p.n_listed - 1));
    s.skipped.push_back({k.str("image"), k.str("reason")});
  }
  s.profiles = read_statistics(r, n_points, copies);
  return p;
}

}  // namespace

void save_training_part(const std::string& path, const TrainingPart& part) {
  write_yaml_atomically(path, [&](cv::FileStorage& fs) { write_part(fs, part); });
}

TrainingPart load_training_part(const std::string& path) {
  return read_with_file_errors(path, "training part", [&] { return read_part(path); });
}

}  // namespace mien::shape
