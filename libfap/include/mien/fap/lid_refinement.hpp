// Eyelids placed from the photo, where a landmarker's shape prior placed them: dlib's landmarks on
// Yale's winks close both eyes by about as much (every subject shuts the image-right eye and
// keeps the other open), so a table learned from them winks with both eyes, a squint. For each
// photo of the chosen expressions, each eye's lids are found by analysis by synthesis: the
// subject's neutral photo is warped (piecewise affine, as a synthesis warps it) with the eye's
// upper lid lowered by a share of its neutral opening and the lower lid raised by another, every
// other point where the landmarks put it, and the pair whose warp looks most like the photo around
// that eye (normalised mean absolute difference, the photo aligned on the neutral by the rigid
// points) replaces the given lids. The eye corners and every other point stay as given.
// Thread-safety: pure functions; the photos are searched on `threads` workers.
#pragma once

#include <string>
#include <vector>

#include "mien/fap/labelled_set.hpp"
#include "mien/shape/scheme.hpp"

namespace mien::fap {

struct LidRefinementOptions {
  std::vector<std::string> expressions;  // whose photos get their lids re-placed (normalised names)
  double step = 0.05;                    // grid step of the two closing shares
  double max_upper = 1.0;                // the upper lid comes down by at most this share
  double max_lower = 0.5;                // the lower lid comes up by at most this share
  void validate() const;
};

// One eye of one photo: what the search chose, and how well the given and the found lids explain
// the photo (normalised mean absolute difference around the eye; lower is better).
struct LidFit {
  std::string image, expression;
  std::string eye;                  // the scheme's contour: "right_eye" or "left_eye"
  double upper = 0.0, lower = 0.0;  // closing shares of the neutral opening found
  double given_opening = 0.0;       // mean lid distance of the given landmarks / the neutral's
  double fitted_opening = 0.0;      // the same for the lids found
  double given_cost = 0.0, fitted_cost = 0.0;
};

// Re-places the lids of every usable sample whose expression is in `options.expressions` and
// whose subject has a usable neutral sample (its first), in place; the others are left as they
// are. Photos are read as grey (IoError naming one that cannot be read). Schemes without the
// "right_eye" and "left_eye" contours come back unchanged, with no fits.
std::vector<LidFit> refine_lids(const shape::Scheme& scheme, std::vector<LoadedSample>& samples,
                                const LidRefinementOptions& options, int threads);

// Throws InvalidArgument naming each of `options.expressions` that no usable sample shows (a
// misspelt name would otherwise leave every lid as given without a word), and "neutral", whose
// lids are what the others are measured from.
void check_lid_expressions(const std::vector<LoadedSample>& samples,
                           const LidRefinementOptions& options);

}  // namespace mien::fap
