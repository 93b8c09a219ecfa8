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

struct PortraitOptions {
  double c1 = 0.05;      // data weight w^d, >= 0: how far the result may drift from the input
  double c2 = 2.0;       // contrast exaggeration of long edges, >= 1
  double sigma = 0.015;  // abstraction: edges with e' well below sigma lose their gradient
  ColourMode colour = ColourMode::kLuminance;
  LongEdgeOptions edges;
  SolverOptions solver;
  void validate() const;
};

// The constraints of eq 14 for one channel `u` (CV_32F) given the edges.
Constraints portrait_constraints(const cv::Mat& u, const LongEdges& edges,
                                 const PortraitOptions& options);

struct PortraitResult {
  cv::Mat image;           // 8-bit, the input's channel count
  SolveReport solve;       // of the last channel solved
  double range_scale = 1;  // < 1 when the result was compressed to fit 8 bits
};

// `image`: 8-bit grey or BGR.
PortraitResult stylize(const cv::Mat& image, const PortraitOptions& options = {});

}  // namespace mien::stylize
