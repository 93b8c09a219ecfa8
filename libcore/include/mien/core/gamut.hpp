// A colour given a new luma keeps its colour differences (each channel minus the luma, as YCrCb
// keeps its chroma) where it can; where that would leave [0, 255], the differences shrink
// together (the colour moves towards grey at that luma) instead of each channel clipping on its
// own, which shifts the hue: a skin highlight brightened past 255 in red came out cyan-white,
// since green and blue still rose. Thread-safety: a pure function.
#pragma once

#include <algorithm>

namespace mien {

// The factor in [0, 1] by which the colour differences `diff` (n channels) are to be scaled so
// that luma + factor * diff lies in [0, 255] on every channel: 1 when it does already. `luma`
// itself is expected in [0, 255].
inline double chroma_fit(double luma, const double* diff, int n) {
  double factor = 1.0;
  for (int c = 0; c < n; ++c) {
    const double v = luma + diff[c];
    if (v > 255.0 && diff[c] > 0) factor = std::min(factor, (255.0 - luma) / diff[c]);
    if (v < 0.0 && diff[c] < 0) factor = std::min(factor, -luma / diff[c]);
  }
  return std::clamp(factor, 0.0, 1.0);
}

}  // namespace mien
