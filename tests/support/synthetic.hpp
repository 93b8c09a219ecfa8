// Synthetic shapes, schemes and images with known answers for the unit tests.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "mien/core/error.hpp"
#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"
#include "mien/shape/similarity.hpp"

namespace mien::test {

// A closed ring of n points (a one-contour scheme, mirror map across the vertical axis).
shape::Scheme ring_scheme(int n);
// Points on an ellipse centred at (cx, cy), point 0 at the top, going clockwise.
shape::Shape ellipse(int n, double cx, double cy, double rx, double ry);
shape::Similarity random_similarity(std::mt19937& rng);
// `s` scaled by `scale` and turned by `roll` (radians) about its centroid, then shifted by (dx,
// dy): a start that is off by a known similarity.
shape::Shape moved_about_centroid(const shape::Shape& s, double scale, double roll, double dx,
                                  double dy);
// A fresh empty folder under the system temp dir, removed when the test process ends.
std::string temp_dir(const std::string& name);
// A frontal 68-point face in the ibug68 order, drawn from simple curves: eye corners 88 px apart,
// mouth 50 px wide, centred at (cx, cy), y down.
shape::Shape face68(double cx = 200, double cy = 200);
// The shipped ibug68 scheme, loaded once.
const shape::Scheme& ibug68();
// $MIEN_DATA, or "" when the data tests must skip.
std::string data_root();

}  // namespace mien::test
