// Learning the expression textures of texture.hpp from a labelled set with photos: every subject's
// (neutral, expression) photo pair is warped onto the canonical expression shape of the table's
// expression; the log luma ratio of each pair (its own median removed, so that a change of
// lighting between the two photos does not count) is averaged, smoothed and bounded; the interiors
// of the open mouths, each relative to its subject's eye-white luma, give one interior (the
// medoid or the mean, InteriorRule).
// Thread-safety: pure functions; learn_textures runs on `threads` workers and its result does not
// depend on their number.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mien/fap/fap_table.hpp"

namespace mien::fap {

// One labelled photo with its landmarks (image coordinates). `photo` is 8-bit, 1 or 3 channels;
// it is shared, not copied.
struct TexturePhoto {
  std::string subject, expression;
  cv::Mat photo;
  shape::Shape shape;
};

// How the open mouths of the set give one interior.
enum class InteriorRule {
  kMedoid,  // the one subject's interior nearest their mean: real teeth, sharp (the default)
  kMean,    // their mean: blurred teeth (a white band), the smallest mean absolute difference
};
inline constexpr EnumNames<InteriorRule, 2> kInteriorRuleNames{
    {{InteriorRule::kMedoid, "medoid"}, {InteriorRule::kMean, "mean"}}};
MIEN_ENUM_FUNCTIONS(InteriorRule, kInteriorRuleNames, interior_rule_from_string, "interior rule")

struct TextureLearnOptions {
  double scale = 1.0;        // texture pixels per frame unit (eye corners 100 units apart)
  // Gaussian smoothing of each pair's log ratio, texture pixels (3: at 1.5 a learned shadow's
  // edge showed on flat, overexposed skin as a grey stain; docs/design-notes.md).
  double ratio_sigma = 3.0;
  // The log ratio is bounded to [-max_darken, max_brighten]. Darkening (creases, smile lines, the
  // shade of an open mouth) transfers between photos; brightening in the shared sets is mostly
  // shadow that left the eye sockets under Yale's top light, and on a face lit otherwise it shows
  // as white patches (docs/design-notes.md), so it is bounded tighter.
  double max_darken = 0.15, max_brighten = 0.1;
  // How the ratio is held: kHard clamps the mean as it is learned and again as it is applied;
  // kSoft stores the mean as it is and bends it (times mu) as it is applied.
  RatioBound ratio_bound = RatioBound::kSoft;
  // A mouth is open when its inner-lip polygon has at least this share of the outer-lip area.
  double open_mouth = 0.12;
  InteriorRule interior = InteriorRule::kMedoid;
  int threads = 1;  // 0: all cores
  void validate() const;
};

// The canonical frame of `table`: the box of its reference and of every expression's canonical
// shape, with a margin of 10 frame units, at `scale`.
TextureFrame texture_frame_for(const FapTable& table, double scale);

// The expression's canonical shape (eq 8 at mu 1 on the table's reference), frame coordinates.
shape::Shape canonical_expression(const FapTable& table, const ExpressionTable& expression);

// Learns the texture of every expression of `table` from `photos` (subjects with a neutral photo
// and photos of the expression; others are left out) into table.textures. An expression without
// a pair gets no texture. Throws InvalidArgument for shapes of another size than the scheme's.
void learn_textures(FapTable& table, const std::vector<TexturePhoto>& photos,
                    const TextureLearnOptions& options = {});

}  // namespace mien::fap
