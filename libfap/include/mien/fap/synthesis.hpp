// From a neutral photo and an expression shape to the expression photo: the mesh, the fold-over
// guard, the piecewise-affine warp and the opened-mouth shading, in one call.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <opencv2/core.hpp>

#include "mien/fap/mesh.hpp"
#include "mien/fap/mouth.hpp"
#include "mien/shape/scheme.hpp"

namespace mien::fap {

struct SynthesisOptions {
  MeshOptions mesh;
  bool limit_foldover = true;  // shorten the move until no triangle folds
  // Shade an opened mouth (mouth.hpp). The triangles inside the inner lips are then shaded over,
  // so their folds neither count nor limit the move.
  bool fill_mouth = true;
};

struct Synthesis {
  cv::Mat image;
  shape::Shape shape;  // the expression landmarks used (after any fold-over limit)
  Mesh mesh;           // triangulated on the requested expression shape (the paper's S_i)
  int folded = 0;      // triangles the requested shape folds
  double step = 1.0;   // fraction of the requested move applied (< 1: fold-over limited)
  int moved_triangles = 0;
  MouthFill mouth;
};

Synthesis synthesise_expression(const cv::Mat& photo, const shape::Scheme& scheme,
                                const shape::Shape& neutral, const shape::Shape& target,
                                const SynthesisOptions& options = {});

}  // namespace mien::fap
