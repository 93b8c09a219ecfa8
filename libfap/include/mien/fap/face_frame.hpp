// The normalised face frame FAP tables live in: shapes are aligned by a similarity on the rigid
// points only (eye corners, nose), so that the expression's own movement is not absorbed by the
// alignment, and the frame is fixed by the reference: outer eye corners 100 px apart, level,
// their midpoint at the origin.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <vector>

#include "mien/shape/scheme.hpp"
#include "mien/shape/similarity.hpp"

namespace mien::fap {

constexpr double kFrameEyeDistance = 100.0;

// Moves `s` so that its outer eye corners are level, kFrameEyeDistance apart, centred on 0.
shape::Shape to_canonical_frame(const shape::Scheme& scheme, const shape::Shape& s);

// The similarity taking `face` onto `reference` by its rigid points.
shape::Similarity rigid_alignment(const shape::Scheme& scheme, const shape::Shape& face,
                                  const shape::Shape& reference);

// Generalised Procrustes on the rigid points: the mean of `reference_set` in the canonical frame,
// iterated until it stops moving.
shape::Shape rigid_mean(const shape::Scheme& scheme,
                        const std::vector<shape::Shape>& reference_set);

}  // namespace mien::fap
