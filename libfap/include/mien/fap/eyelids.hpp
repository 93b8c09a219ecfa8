// Eyelids that an expression closes. Sleepiness and a wink move the upper lid down by a share of
// the iris diameter; at a large mu, or on a narrow eye, that takes it below the lower lid, and the
// eye's triangles turn inside out (the iris drawn twice, above and below, in a grey box). A lid
// that closes stops at the other lid instead: the eye shuts to a slit, and a larger mu cannot open
// it again. And where the mesh of the closed eye cuts across its lids (on the closed shape the lids
// lie on one line, and Delaunay may join the brows to the lower lid across it, so that a tall
// sliver from the brow to the slit shows the iris: shards above the eye at mu 2) or folds more
// triangles, the closing eye is triangulated on its open shape instead (synthesis.cpp).
// Thread-safety: pure functions; safe from any number of threads.
#pragma once

#include "mien/fap/mesh.hpp"
#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::fap {

// The gap (px) a closed eye keeps between its lids: its triangles stay thin, not folded.
inline constexpr double kLidGap = 0.5;

// `target` with each upper-lid point of the scheme's "right_eye" and "left_eye" contours that lies
// less than kLidGap above the lower lid (across the line between the eye's corners) moved along
// that line's normal to kLidGap above it, and then each lower-lid point less than kLidGap below
// the upper lid to kLidGap below it. The corners and which half of the contour is the upper lid
// are read from `neutral`, where the eye is open. Other points, and eyes that do not close so far,
// come back unchanged; so does everything in schemes without the contours.
shape::Shape close_crossing_lids(const shape::Scheme& scheme, const shape::Shape& neutral,
                                 const shape::Shape& target);

// Whether every edge of the scheme's eye contours ("right_eye", "left_eye", closed) is an edge of
// a triangle of `mesh`.
bool keeps_eye_contours(const Mesh& mesh, const shape::Scheme& scheme);

// The shape to triangulate a move from `neutral` to `target` on (build_mesh's topology) when the
// target's own mesh does not keep the eye contours: `target`, with the points of each eye contour
// whose opening (polygon area) is smaller in `target` than in `neutral` taken from `neutral`.
shape::Shape meshing_shape(const shape::Scheme& scheme, const shape::Shape& neutral,
                           const shape::Shape& target);

}  // namespace mien::fap
