#include "synthetic.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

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

shape::Similarity random_similarity(std::mt19937& rng) {
  std::uniform_real_distribution<double> scale(0.5, 2.0), angle(-M_PI, M_PI), shift(-50, 50);
  return shape::Similarity::from_scale_rotation(scale(rng), angle(rng), shift(rng), shift(rng));
}

std::string temp_dir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path p =
      fs::temp_directory_path() / ("mien_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string data_root() {
  const char* d = std::getenv("MIEN_DATA");
  return d ? d : "";
}

}  // namespace mien::test
