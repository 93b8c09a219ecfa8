// The profile models of the ASM (Cootes et al. 1995, section 5; the paper's fitting step 2): for
// every point and pyramid level, a Gaussian model of the descriptors found there in training.
// What a descriptor is lives in descriptor.hpp. Thread-safety: pure functions.
#pragma once

#include <vector>

#include "mien/shape/descriptor.hpp"

namespace mien::shape {

struct ProfileOptions {
  DescriptorKind kind = DescriptorKind::kHog;
  int levels = 3;  // image pyramid levels (level 0 is the working resolution)
  // k: a profile has 2k+1 samples, a patch (2k+1)^2 pixels, a kHog descriptor 4x4 cells of k/2
  // pixels (k = 16: 32 x 32 pixels)
  int half_length = 16;
  int search_half_length = 3;    // m: candidate offsets -m..m (along the normal, or in x and y)
  double face_rms_px = 80.0;     // the working resolution: RMS radius of the face in pixels
  double regularisation = 0.05;  // added to the covariance diagonal, times its mean variance
  // Sample and search in a frame rotated so that the face is upright (eye corners level): the
  // descriptors then do not have to cover head roll.
  bool upright = true;
  void validate() const;
  // Length of one descriptor.
  int descriptor_length() const { return descriptor(kind).length(half_length); }
};

struct ProfileModel {
  ProfileOptions options;
  // levels x points
  std::vector<std::vector<PointProfileModel>> models;
  int n_levels() const { return static_cast<int>(models.size()); }
};

// The models are built from their training statistics: profile_statistics.hpp.

}  // namespace mien::shape
