// Drawn stars whose corners are the landmarks: an ASM training set with known answers.
#pragma once

#include <string>
#include <vector>

#include "mien/shape/landmark_io.hpp"
#include "mien/shape/train.hpp"

namespace mien::test {

constexpr int kStarPoints = 12;

// Star corners: alternating outer and inner radius, point 0 at the top.
shape::Shape star(double cx, double cy, double r, double aspect, double angle);
// The star filled on a 240x220 grey image, blurred, with noise.
cv::Mat draw_star(const shape::Shape& s);

struct StarSet {
  std::string dir;
  std::vector<shape::ListEntry> entries;
  std::vector<shape::Shape> truths;
};
// `count` random stars written as PNG and .pts into a fresh folder `name`.
StarSet make_star_set(const std::string& name, int count, unsigned seed);
// Training options that suit the stars (no detector).
shape::TrainOptions star_options(shape::DescriptorKind kind);

}  // namespace mien::test
