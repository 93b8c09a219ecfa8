// The neutral photo's mouth as the synthesis of an opened mouth reads it (mouth.cpp): the box it
// works in, the lip tone, and whether the mouth is open, shows teeth, or holds something lighter
// than the lips. Internal to libfap.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mien/shape/scheme.hpp"
#include "mien/shape/shape.hpp"

namespace mien::fap::detail {

// Interior colour of an open neutral mouth is used above this area (px^2).
constexpr double kOpenNeutralArea = 30.0;

// Where the work happens: the expression's opening in a box around its lips, and the neutral
// mouth in the box of its lips (masks stay box-sized, not photo-sized).
struct MouthRegion {
  std::vector<cv::Point2f> open_poly, neutral_poly, lips, neutral_lips;
  cv::Rect box, nbox;
  cv::Point2f offset, noff;
  cv::Mat opening;        // box-sized: the expression's inner-lip polygon
  cv::Mat neutral_mouth;  // the photo in nbox
};

// The expression's and the neutral's boxes around the lips; false where either lies outside the
// photo.
bool find_region(const cv::Mat& warped, const cv::Mat& photo, const shape::Shape& neutral,
                 const shape::Shape& expressed, const shape::Contour* outer, MouthRegion& m);

// 8-bit luma of a colour of a photo with `channels` (a grey photo: its one channel).
double luma(const cv::Scalar& c, int channels);
// The luma of a colour made for a photo of `channels` (a grey photo takes the channels' mean).
double luma3(const cv::Vec3d& v, int channels);

// What the neutral mouth shows.
struct NeutralMouth {
  cv::Scalar tone;                // the lip tone (0 without outer lips)
  bool open = false;              // its inside is not lip (or the lips are apart)
  double teeth_fraction = 0.0;    // the share of the band between the lips that looks like teeth
  bool shows_teeth = false;       // enough of it to be open with teeth
  bool some_teeth_light = false;  // some teeth, and lighter inside than the lips on average
  bool apart_light = false;       // lips apart by their share, a quarter of the inside lighter
};

NeutralMouth read_neutral_mouth(const MouthRegion& m, const cv::Mat& photo,
                                const shape::Shape& neutral, const shape::Contour* outer,
                                double neutral_area);

}  // namespace mien::fap::detail
