#include "mien/shape/profile.hpp"

#include <string>

#include "mien/core/error.hpp"

namespace mien::shape {

void ProfileOptions::validate() const {
  const char* w = "ProfileOptions";
  check(levels >= 1 && levels <= 6, w, "levels", levels, "1..6");
  check(half_length >= 1 && half_length <= 20, w, "half_length", half_length, "1..20");
  check(search_half_length >= 1 && search_half_length <= 30, w, "search_half_length",
        search_half_length, "1..30");
  check(face_rms_px >= 10.0 && face_rms_px <= 500.0, w, "face_rms_px", face_rms_px, "10..500");
  check(regularisation >= 0.0 && regularisation <= 1e3, w, "regularisation", regularisation,
        "0..1000");
}

}  // namespace mien::shape
