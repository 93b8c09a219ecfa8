// The portrait filter of the paper, eq 14, in the gradient-domain framework:
//   d = u, w^d = c1, g^x = u_x cos^2(e^o) n, g^y = u_y sin^2(e^o) n, w^x = w^y = 1,
//   n(p) = c2 (1 - exp(-e'(p)^2 / (2 sigma^2))).
// Long edges keep (c2 > 1: exaggerate) their contrast, short texture edges lose theirs, and c1
// ties the result to the input's colours.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "mien/core/enum_names.hpp"
#include "mien/stylize/gradient_domain.hpp"
#include "mien/stylize/long_edges.hpp"

namespace mien::stylize {

enum class ColourMode {
  kLuminance,   // filter the luma Y and carry the chroma Cr, Cb (one solve)
  kPerChannel,  // filter B, G and R, each with the luminance's edges (three solves)
};
inline constexpr EnumNames<ColourMode, 2> kColourModeNames{
    {{ColourMode::kLuminance, "luminance"}, {ColourMode::kPerChannel, "per-channel"}}};
MIEN_ENUM_FUNCTIONS(ColourMode, kColourModeNames, colour_mode_from_string, "colour mode")

// Named looks: the three eq 14 parameters chosen together (docs/styles.png shows each on the
// demo face). soft: light smoothing, the photo still shows; portrait: flat skin and clean long
// outlines, the paper's look and the default; sketch: the same more abstract, in grey.
enum class PortraitStyle { kSoft, kPortrait, kSketch };
inline constexpr EnumNames<PortraitStyle, 3> kPortraitStyleNames{
    {{PortraitStyle::kSoft, "soft"},
     {PortraitStyle::kPortrait, "portrait"},
     {PortraitStyle::kSketch, "sketch"}}};
MIEN_ENUM_FUNCTIONS(PortraitStyle, kPortraitStyleNames, portrait_style_from_string, "style")

struct PortraitOptions {
  double c1 = 0.02;     // data weight w^d, >= 0: how far the result may drift from the input
  // Contrast exaggeration of long edges, >= 1. 2.7 since 2026-12-24 (2.5 before): the least of
  // 2.5, 2.6, 2.7, 2.8 and 3.0 that keeps the strongest edges' contrast at 1.0 of the input's or
  // more on 95% of 155 HELEN training photos (docs/design-notes.md, "The portrait filter").
  double c2 = 2.7;
  double sigma = 0.03;  // abstraction: edges with e' well below sigma lose their gradient
  bool grey = false;    // a grey portrait (the filtered luma alone)
  // c1 holds for a picture of this many pixels and is scaled by reference / pixels for another,
  // so that the data term reaches as far across the picture (1 / sqrt(c1) px at the reference):
  // a 320 x 243 face is not tied more loosely to its tone than a 1 MP one. 0: c1 as given.
  double reference_pixels = 1e6;
  // Halo guard: each solved pixel is kept within the input's range over (2 r + 1)^2 pixels around
  // it (plus 2 grey levels), where eq 14's exaggerated steps would overshoot. 0: off, the raw
  // eq 14 with its halos.
  int halo_radius = 4;
  ColourMode colour = ColourMode::kLuminance;
  LongEdgeOptions edges;
  SolverOptions solver;
  void validate() const;
};

// The options of a style (the defaults of PortraitOptions are kPortrait's).
PortraitOptions portrait_style(PortraitStyle style);

// The constraints of eq 14 for one channel `u` (CV_32F) given the edges.
Constraints portrait_constraints(const cv::Mat& u, const LongEdges& edges,
                                 const PortraitOptions& options);

struct PortraitResult {
  cv::Mat image;      // 8-bit, the input's channel count
  SolveReport solve;  // of the last channel solved
};

// `image`: 8-bit grey or BGR.
PortraitResult stylize(const cv::Mat& image, const PortraitOptions& options = {});

}  // namespace mien::stylize
