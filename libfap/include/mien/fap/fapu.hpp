// MPEG-4 face animation parameter units (eq 5 of the paper) and the unit each landmark moves in
// (Table 1), for the three unit choices the toolkit offers for the ablation.
// Thread-safety: pure functions and value types; safe from any number of threads.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "mien/core/enum_names.hpp"
#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::fap {

enum class FapuMode {
  kPaper,        // each FAP group's own unit (Table 1): MNSO, MWO, ENSO, ESO, IRISDO
  kInterOcular,  // one unit for every moved point: ESO, the distance between the eye centres
  kPixels,       // pixels of the normalised face (eye corners 100 px apart, see face_frame.hpp)
};
inline constexpr EnumNames<FapuMode, 3> kFapuModeNames{{{FapuMode::kPaper, "paper"},
                                                        {FapuMode::kInterOcular, "inter-ocular"},
                                                        {FapuMode::kPixels, "pixels"}}};
MIEN_ENUM_FUNCTIONS(FapuMode, kFapuModeNames, fapu_mode_from_string, "FAPU choice")

// The name pixels-mode units carry in tables.
constexpr const char* kPixelUnit = "px";

// The value of every FAPU of `scheme` on `face` (eq 5), in the face's own frame. Throws
// InvalidArgument naming the unit if one is not positive (a degenerate or upside-down face).
std::map<std::string, double> measure_fapu(const shape::Scheme& scheme, const shape::Shape& face);
// The same values, whatever their sign (a closed eye's IRISDO is about 0, or below); throws only
// for a face of another size than the scheme's.
std::map<std::string, double> fapu_values(const shape::Scheme& scheme, const shape::Shape& face);

// For every landmark and axis, the unit its displacement is measured in, or "" when no FAP group
// moves it along that axis. The first group listing a point for an axis decides.
struct PointUnits {
  std::vector<std::string> x, y;
};
PointUnits point_units(const shape::Scheme& scheme, FapuMode mode);

// The size of each point's unit on `face`: 0 where the point does not move.
struct UnitSizes {
  std::vector<double> x, y;
};
UnitSizes unit_sizes(const shape::Scheme& scheme, const PointUnits& units,
                     const shape::Shape& face);
// The same from FAPU values already measured (`fapu`: every unit `units` names, all positive).
UnitSizes unit_sizes(const shape::Scheme& scheme, const PointUnits& units,
                     const std::map<std::string, double>& fapu);

}  // namespace mien::fap
