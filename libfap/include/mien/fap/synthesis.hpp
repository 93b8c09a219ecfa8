// From a neutral photo and an expression shape to the expression photo: lids that close meet, the
// mesh, the fold-over guard, the piecewise-affine warp, the expression's ratio image and the
// opened-mouth fill, in one call.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mien/core/enum_names.hpp"
#include "mien/fap/mesh.hpp"
#include "mien/fap/mouth.hpp"
#include "mien/shape/scheme.hpp"

namespace mien::fap {

// How a move that would fold triangles over is kept from doing so.
enum class FoldLimit {
  kLocal,   // hold back only the points of the folding triangles; the rest moves in full
  kGlobal,  // shorten the whole move until nothing folds (the first sessions' rule: a larger mu
            // can then give a smaller expression)
  kNone,    // warp as asked, folds and all
};
inline constexpr EnumNames<FoldLimit, 3> kFoldLimitNames{
    {{FoldLimit::kLocal, "local"}, {FoldLimit::kGlobal, "global"}, {FoldLimit::kNone, "none"}}};
MIEN_ENUM_FUNCTIONS(FoldLimit, kFoldLimitNames, fold_limit_from_string, "fold-over limit")

struct SynthesisOptions {
  MeshOptions mesh;
  FoldLimit fold_limit = FoldLimit::kLocal;
  // Shade an opened mouth (mouth.hpp). The triangles inside the inner lips are then shaded over,
  // so their folds neither count nor limit the move.
  bool fill_mouth = true;
  // Warp through a finer mesh around the eyes (eye_skin.hpp): the lids and their creases bend
  // smoothly instead of at the lid landmarks. Where that finer mesh would fold, the landmarks'
  // mesh warps. false: the landmarks' mesh everywhere.
  bool eye_skin = true;
};

struct Synthesis {
  cv::Mat image;
  shape::Shape neutral;   // the neutral landmarks meshed (crossed inner lips made to meet)
  shape::Shape shape;     // the expression landmarks used (after any fold-over limit)
  Mesh mesh;              // triangulated on the requested expression shape (the paper's S_i)
  shape::Shape topology;  // the shape `mesh` was triangulated on (the expression, its eyes open)
  bool eye_skin = false;  // the photo was warped through the finer mesh around the eyes
  int folded = 0;         // triangles the requested shape folds
  double step = 1.0;      // the smallest fraction of its requested move that any point made
  // Per landmark, the fraction of its requested move it made (< 1: held back by the fold limit).
  std::vector<double> fraction;
  int moved_triangles = 0;
  int ratio_pixels = 0;  // pixels the ratio image changed
  MouthFill mouth;
};

// The landmarks the fold limit held back, with the fraction of their move each made.
std::vector<std::pair<int, double>> limited_points(const Synthesis& s);

// The geometry alone (mesh, fold limit, the expression landmarks used) for a photo of `image`
// size: what synthesise_expression warps. No pixels are touched.
Synthesis plan_expression(cv::Size image, const shape::Scheme& scheme, const shape::Shape& neutral,
                          const shape::Shape& target, const SynthesisOptions& options = {});

// `texture` (may be null: geometry only) is the expression's learned texture (texture_apply.hpp).
Synthesis synthesise_expression(const cv::Mat& photo, const shape::Scheme& scheme,
                                const shape::Shape& neutral, const shape::Shape& target,
                                const SynthesisOptions& options = {},
                                const TextureRequest* texture = nullptr);

}  // namespace mien::fap
