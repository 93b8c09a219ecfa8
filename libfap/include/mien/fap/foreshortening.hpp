// A turned face's far side is foreshortened more than its near side, so a frontal move in x that
// eq 8 gives both sides alike carries the far mouth corner out past the cheek and the nose (and
// the fold limit then holds the whole smile back). This measures, per landmark, how much shorter
// or longer the face is on the landmark's side than on average, from the face's own landmarks:
// the distance from the face's midline to each end of a mirrored span (the mouth corners, the eye
// centres), the midline taken from the scheme's self-mirrored points at the span's height.
// Thread-safety: pure functions.
#pragma once

#include <vector>

#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::fap {

// Frontal faces are not symmetric either: on Yale's 127 frontal photos a side's distance from the
// midline differs from the mean of the two by up to 0.12 of it (mouth 0.122, eyes 0.125; median
// 0.024 and 0.030). So much of a difference is the face's own, not a turn, and is left alone: a
// side's factor is 1 plus what its relative difference has beyond this.
constexpr double kFrontalAsymmetry = 0.12;
// Limits of a side's factor: a face turned so far that its midline leaves a span (one side
// hidden) gets no more than this.
constexpr double kMinSideFactor = 0.25, kMaxSideFactor = 1.75;

// Per landmark, the factor for its x move: for a span whose ends are mirror images in the scheme
// (its FAPU definitions along x or as a distance: MWO's corners, ESO's eyes), each side's
// distance from the midline over the mean of the two, less kFrontalAsymmetry either way; a point
// takes the span nearest its height in `reference` (the table's mean neutral face, the frame's),
// its side's factor reached at the span's end and faded linearly to 1 at the midline. 1 for a
// frontal face up to the face's own asymmetry, and where no span applies. `face` is in the frame of
// `reference` (face_frame.hpp).
std::vector<double> side_foreshortening(const shape::Scheme& scheme, const shape::Shape& face,
                                        const shape::Shape& reference);

}  // namespace mien::fap
