// Applying the expression textures of texture.hpp to a warped photo: the ratio image warped from
// the canonical expression shape onto the synthesised one and multiplied in (its log scaled by mu,
// so that the texture's strength follows the geometry's), and the mouth interior warped the same
// way for the opened-mouth fill (mouth.hpp).
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mien/fap/fap_table.hpp"
#include "mien/fap/mesh.hpp"
#include "mien/fap/mu.hpp"
#include "mien/fap/warp.hpp"

namespace mien::fap {

struct TextureRequest {
  const TextureFrame* frame = nullptr;
  const ExpressionTexture* texture = nullptr;    // null: nothing to apply
  std::vector<cv::Point2d> canonical;            // the canonical expression shape, texture pixels
  double strength = 1.0;                         // the log ratio's factor: mu
  double max_darken = 0.15, max_brighten = 0.1;  // the table's bounds of the applied log ratio
  RatioBound ratio_bound = RatioBound::kSoft;    // and how they hold it
  bool ratio = false, interior = false;
  InteriorReference interior_reference = InteriorReference::kEyeWhiteColour;
};

// What `mode` asks of the table's texture of `expression` at `mu` (strength (mu_x + mu_y) / 2).
// Without a learned texture the request is empty (texture null).
TextureRequest texture_request(const FapTable& table, const std::string& expression,
                               const ApplyOptions& mu, TextureMode mode);

// Multiplies the luma of `warped` (8-bit) inside the face by exp(strength * log ratio), the ratio
// image warped from the canonical shape onto `expressed` through the mesh's landmark triangles,
// the exponent bounded to [-max_darken, max_brighten] as the table's ratio_bound says;
// the colour differences stay (every channel moves by the luma's change). Pixels where the ratio
// is 1 stay bit for bit. Returns the number of pixels changed.
int apply_ratio_image(cv::Mat& warped, const Mesh& mesh, const shape::Shape& expressed,
                      const TextureRequest& request);

// The learned mouth interior over `box` of the photo (CV_32FC3, colour / face luma), warped from
// the canonical shape onto `expressed`; covered where it is known. Empty when none was learned.
FrameWarp interior_in_photo(const Mesh& mesh, const shape::Shape& expressed,
                            const TextureRequest& request, cv::Rect box);

}  // namespace mien::fap
