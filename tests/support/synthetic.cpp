#include "synthetic.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace mien::test {

shape::Scheme ring_scheme(int n) {
  shape::Scheme s;
  s.name = "ring" + std::to_string(n);
  s.n_points = n;
  for (int i = 0; i < n; ++i) s.mirror.push_back((n - i) % n);
  shape::Contour c;
  c.name = "ring";
  c.closed = true;
  for (int i = 0; i < n; ++i) c.points.push_back(i);
  s.contours.push_back(c);
  s.regions["ring"] = c.points;
  s.outer_eye_corners = {n / 4, 3 * n / 4};
  s.eyes = {{n / 4}, {3 * n / 4}};
  s.rigid_points = c.points;
  return s;
}

shape::Shape ellipse(int n, double cx, double cy, double rx, double ry) {
  shape::Shape s(n);
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * M_PI * i / n;
    s.set(i, cx + rx * std::sin(t), cy - ry * std::cos(t));
  }
  return s;
}

shape::Shape moved_about_centroid(const shape::Shape& s, double scale, double roll, double dx,
                                  double dy) {
  const Eigen::RowVector2d c = s.centroid();
  const shape::Similarity to_origin =
      shape::Similarity::from_scale_rotation(1.0, 0.0, -c.x(), -c.y());
  const shape::Similarity back =
      shape::Similarity::from_scale_rotation(scale, roll, c.x() + dx, c.y() + dy);
  return (back * to_origin).apply(s);
}

shape::Similarity random_similarity(std::mt19937& rng) {
  std::uniform_real_distribution<double> scale(0.5, 2.0), angle(-M_PI, M_PI), shift(-50, 50);
  return shape::Similarity::from_scale_rotation(scale(rng), angle(rng), shift(rng), shift(rng));
}

namespace {
// The folders temp_dir made, removed when the test process ends (MIEN_KEEP_TEST_FILES=1 keeps
// them for a look): every run used to leave some eighty folders in the system temp dir.
class TempFolders {
 public:
  void add(const std::filesystem::path& p) { folders_.push_back(p); }
  ~TempFolders() {
    const char* keep = std::getenv("MIEN_KEEP_TEST_FILES");
    if (keep && std::string(keep) == "1") return;
    std::error_code ignored;  // a folder a test removed itself is fine
    for (const auto& p : folders_) std::filesystem::remove_all(p, ignored);
  }

 private:
  std::vector<std::filesystem::path> folders_;
};
}  // namespace

std::string temp_dir(const std::string& name) {
  namespace fs = std::filesystem;
  static TempFolders made;
  const fs::path p =
      fs::temp_directory_path() / ("mien_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  made.add(p);
  return p.string();
}

std::string data_root() {
  const char* d = std::getenv("MIEN_DATA");
  return d ? d : "";
}

const shape::Scheme& ibug68() {
  static const shape::Scheme s = shape::find_scheme("ibug68");
  return s;
}

shape::Shape face68(double cx, double cy) {
  std::vector<std::pair<double, double>> p;
  for (int i = 0; i <= 16; ++i) {  // jaw: the lower half of an ellipse
    const double t = M_PI - M_PI * i / 16;
    p.push_back({70 * std::cos(t), 80 * std::sin(t)});
  }
  for (int i = 0; i < 5; ++i) p.push_back({-55 + 10 * i, -40 - 4 * std::sin(M_PI * i / 4)});
  for (int i = 0; i < 5; ++i) p.push_back({15 + 10 * i, -40 - 4 * std::sin(M_PI * i / 4)});
  for (int i = 0; i < 4; ++i) p.push_back({0, -30 + 10 * i});
  for (int i = 0; i < 5; ++i) p.push_back({-12 + 6 * i, 10 + (i == 2 ? 2 : 0)});
  const double eye[6][2] = {{-12, 0}, {-4, -5}, {4, -5}, {12, 0}, {4, 5}, {-4, 5}};
  for (const auto& e : eye) p.push_back({-32 + e[0], -25 + e[1]});
  for (const auto& e : eye) p.push_back({32 + e[0], -25 + e[1]});
  const double outer[12][2] = {{-25, 40}, {-16, 34}, {-7, 32}, {0, 33}, {7, 32},  {16, 34},
                               {25, 40},  {16, 47},  {7, 50},  {0, 50}, {-7, 50}, {-16, 47}};
  for (const auto& o : outer) p.push_back({o[0], o[1]});
  const double inner[8][2] = {{-20, 40}, {-8, 38}, {0, 38}, {8, 38},
                              {20, 40},  {8, 42},  {0, 42}, {-8, 42}};
  for (const auto& o : inner) p.push_back({o[0], o[1]});
  shape::Shape s(int(p.size()));
  for (size_t i = 0; i < p.size(); ++i) s.set(int(i), cx + p[i].first, cy + p[i].second);
  return s;
}

}  // namespace mien::test
