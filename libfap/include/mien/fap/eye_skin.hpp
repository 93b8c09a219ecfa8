// Extra vertices for the warp's mesh around the eyes. Each lid has two landmarks between its
// corners, so a piecewise-affine warp bends a closing lid at them: the lid line and the crease
// above it come out as kinked polylines (an "M" over a sleepy eye). Points halfway along each lid
// segment, moved along the lid by a monotone cubic through its landmarks' moves (and kept above
// the other lid), and a row of points in the lid skin halfway up to the brow, moved by the mean of
// the lid's and the brow's move there, and the brow's own midpoints, moved along it as the lids'
// are, make the warp bend smoothly along the lids and the brow; up the skin it stays linear, as
// the landmarks' mesh has it; everywhere else the mesh is the landmarks' (the paper's eq 9-11 on
// a finer mesh). A thin-plate spline of the eye's and brow's moves was tried
// first: smoother still, but Yale's held-out eyes came out further from the real ones.
// Thread-safety: pure functions; safe from any number of threads.
#pragma once

#include <opencv2/core/types.hpp>
#include <vector>

#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::fap {

// The extra points on `neutral`, eye by eye (the scheme's "right_eye" with "right_brow", then
// "left_eye" with "left_brow"): 3 on the upper lid, 3 on the lower lid, 5 in the upper lid's skin
// and one between each two brow points (4 on a brow of 5). Empty for a scheme without those
// contours or an eye whose lids cannot be told apart.
std::vector<cv::Point2d> eye_skin_points(const shape::Scheme& scheme, const shape::Shape& neutral);

// Where eye_skin_points(scheme, neutral) go when the landmarks move from `neutral` to `moved`.
std::vector<cv::Point2d> move_eye_skin(const shape::Scheme& scheme, const shape::Shape& neutral,
                                       const shape::Shape& moved);

// `s` with `extra` appended as further points.
shape::Shape with_points(const shape::Shape& s, const std::vector<cv::Point2d>& extra);

}  // namespace mien::fap
