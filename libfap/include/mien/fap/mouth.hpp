// The opened mouth. Warping a closed mouth open stretches the thin band of lip between the inner
// lip contours over the whole opening. With a mouth interior learned from the labelled set
// (texture.hpp) the whole new opening is filled with it, scaled to the face's luma, with feathered
// edges; an interior learned from grey photos takes the lips' hue on a colour face and is made no
// darker than the shaded cavity. Without one, the pixels of the opening whose texture
// comes from outside the neutral opening are shaded: with the neutral mouth's own interior colour
// when it was open, else as an oral cavity (a dark tone of the lips, darkest in the middle); pixels
// whose texture came from the neutral opening keep it, and so does a neutral mouth that shows teeth
// (20% or more of the band between its lips brighter than the lips and the face, and nearly grey)
// although its inner-lip points were placed together. Inner-lip points placed apart over a closed
// mouth (lip colour between them) open it only by the expression's growth of their polygon.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <opencv2/core.hpp>

#include "mien/fap/mesh.hpp"
#include "mien/fap/texture_apply.hpp"
#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::fap {

struct MouthFill {
  bool applied = false;
  double neutral_area = 0.0, expression_area = 0.0;  // inner-lip polygon areas, px^2
  // The part of the expression's polygon taken as open, px^2: all of it, or (the neutral inner
  // lips enclosing lip, not an opening) its growth over the neutral's.
  double opening_area = 0.0;
  int shaded_pixels = 0;        // pixels of the opening shaded
  double teeth_fraction = 0.0;  // of the neutral outer-lip area: >= 0.12 means an open mouth
  bool cavity = false;          // the neutral mouth was closed
  bool learned = false;         // filled with the learned interior
  bool own_teeth = false;       // the neutral's teeth kept, parted by the cavity
  bool own_interior = false;    // teeth missed, but open: its inside kept (or just stretched)
};

// `warped` is `photo` warped by `mesh` to `expressed`. Uses the scheme's contours "inner_lips"
// (and "outer_lips" for the lip colour); does nothing without them or when the opening did not
// grow. `texture` (may be null) brings the learned interior.
MouthFill fill_open_mouth(cv::Mat& warped, const cv::Mat& photo, const Mesh& mesh,
                          const shape::Scheme& scheme, const shape::Shape& neutral,
                          const shape::Shape& expressed, const TextureRequest* texture = nullptr);

// A closed mouth's inner lip contours meet, and a fitted or annotated shape often has them cross
// by a pixel or two (the upper inner lip below the lower one). Such crossings fold the lip
// triangles of any move that opens the mouth. This moves each crossing point of the "inner_lips"
// contour to the middle between itself and the other lip (measured across the line between the
// contour's two ends along the mouth, the corners), so that the lips meet instead of crossing.
// Shapes without crossings, or schemes without the contour, come back unchanged.
shape::Shape uncross_inner_lips(const shape::Scheme& scheme, const shape::Shape& s);

// The inner lips brought together: each point of the "inner_lips" contour moves across the mouth
// towards the midline between the two lips at its place along the mouth, keeping `keep` (0..1) of
// its distance from it, so that the polygon keeps about `keep` of its area and its corners stay.
// Used where the neutral inner-lip points lie apart on a closed mouth: only the expression's growth
// of the polygon is an opening. Shapes without the contour come back unchanged.
shape::Shape narrow_inner_lips(const shape::Scheme& scheme, const shape::Shape& s, double keep);

}  // namespace mien::fap
