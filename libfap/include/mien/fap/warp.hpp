// Piecewise-affine texture mapping (section 2.3 of the paper, eq 9-11): every pixel of a moved
// triangle of the expression mesh takes the colour at the same barycentric coordinates in the
// neutral triangle; the other pixels keep the neutral photo's.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mien/fap/mesh.hpp"

namespace mien::fap {

// The affine map of each triangle from its expression position (`to`) back to the neutral one
// (`from`): from = A * (to, 1). Equal to eq 11 with the barycentric coordinates of eq 9.
std::vector<cv::Matx23d> triangle_affines(const Mesh& mesh, const std::vector<cv::Point2d>& from,
                                          const std::vector<cv::Point2d>& to);

struct WarpResult {
  cv::Mat image;            // same size and type as the input
  int moved_triangles = 0;  // triangles resampled
  cv::Rect region;          // the pixels that could change (box of the moved triangles)
  std::vector<int> folded;  // triangles that fold in `to` (folded_triangles)
};

// Warps `image` (8-bit, 1 or 3 channels) from the mesh's vertices to `to` with bilinear sampling
// (cv::remap). A triangle moved by less than 1e-6 px is left as it is.
WarpResult warp_piecewise_affine(const cv::Mat& image, const Mesh& mesh,
                                 const std::vector<cv::Point2d>& to);

// The same piecewise-affine resampling between two frames (a photo and the canonical texture
// frame, either way): every pixel of `box` (destination coordinates) covered by a triangle at
// `to` takes `source`'s value (any depth and channel count) at the same barycentric coordinates of
// the triangle at `from`. Pixels no triangle covers are 0, and 0 in `covered`.
struct FrameWarp {
  cv::Mat image;    // box-sized, the source's type
  cv::Mat covered;  // CV_8U: 255 where a triangle covers the pixel
  cv::Rect box;
};
FrameWarp warp_between_frames(const cv::Mat& source,
                              const std::vector<std::array<int, 3>>& triangles,
                              const std::vector<cv::Point2d>& from,
                              const std::vector<cv::Point2d>& to, cv::Rect box);

}  // namespace mien::fap
