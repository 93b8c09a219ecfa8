// The face detector the ASM starts from (OpenCV's Haar cascades from opencv-data), and the learned
// mapping from its box to the initial shape. The detector's settings travel with the model so
// that test-time boxes follow the training convention.
#pragma once

#include <opencv2/core/types.hpp>
#include <opencv2/objdetect.hpp>
#include <string>
#include <vector>

#include "mien/shape/shape.hpp"

namespace mien::shape {

struct DetectorConfig {
  std::string cascade =
      "haarcascade_frontalface_alt2.xml";  // a name in the cascade folder or a path
  double scale_factor = 1.1;
  int min_neighbors = 3;
  int min_size_px = 40;   // in the (possibly downscaled) detection image
  int max_side_px = 640;  // larger images are downscaled to this for detection
  void validate() const;
};

// The folder of OpenCV's cascades ($MIEN_CASCADE_DIR, else the opencv-data folder).
std::string cascade_dir();
std::string resolve_cascade_path(const std::string& name_or_path);

// Thread-safety: none. cv::CascadeClassifier keeps per-call state, so detect() is not const and
// a batch uses one detector per thread.
class FaceDetector {
 public:
  explicit FaceDetector(const DetectorConfig& config);
  // Faces in image coordinates, largest first. `gray` is 8-bit single channel.
  std::vector<cv::Rect2d> detect(const cv::Mat& gray);
  const DetectorConfig& config() const { return config_; }

 private:
  DetectorConfig config_;
  cv::CascadeClassifier cascade_;
};

// Where the face's landmarks sit inside a box: the mean of (p - box centre) / box width.
struct BoxMapping {
  Shape mean_in_box;
  int n_samples = 0;
  double rms_error = 0.0;  // RMS of the training shapes' deviation from the mean, in box widths
  bool valid() const { return n_samples > 0 && !mean_in_box.empty(); }
};
enum class BoxSource { kDetector, kPoints };

Shape place_in_box(const BoxMapping& mapping, const cv::Rect2d& box);
Shape normalise_to_box(const Shape& s, const cv::Rect2d& box);
// The box a .pts-derived start uses: the points' bounding box.
cv::Rect2d points_box(const Shape& s);
// The detection that belongs to the annotated face, if any: its centre within a quarter of the
// shape's box from the shape's centroid, its width within a factor 2 of the box's, and an
// intersection over union of at least 0.25; the best overlapping one. -1 if none.
int match_detection(const std::vector<cv::Rect2d>& detections, const Shape& truth);

}  // namespace mien::shape
