// The opened mouth. Warping a closed mouth open stretches the thin band of lip between the inner
// lip contours over the whole opening. The pixels of the expression's opening whose texture comes
// from outside the neutral opening are therefore shaded instead, when that texture is mostly lip
// (within a colour distance of the lips' median tone): with the neutral mouth's own interior
// colour when it was open, else as an oral cavity (a dark tone of the lips, darkest in the
// middle), with feathered edges. Pixels whose texture came from the neutral opening keep it, and so
// does an opening whose texture is mostly teeth that the inner-lip landmarks missed.
#pragma once

#include <opencv2/core.hpp>

#include "mien/fap/mesh.hpp"
#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::fap {

struct MouthFill {
  bool applied = false;
  double neutral_area = 0.0, expression_area = 0.0;  // inner-lip polygon areas, px^2
  int shaded_pixels = 0;                             // pixels of the opening shaded
  bool cavity = false;  // shaded as a dark cavity (the neutral mouth was closed)
};

// `warped` is `photo` warped by `mesh` to `expressed`. Uses the scheme's contours "inner_lips"
// (and "outer_lips" for the lip colour); does nothing without them or when the opening did not
// grow.
MouthFill fill_open_mouth(cv::Mat& warped, const cv::Mat& photo, const Mesh& mesh,
                          const shape::Scheme& scheme, const shape::Shape& neutral,
                          const shape::Shape& expressed);

}  // namespace mien::fap
