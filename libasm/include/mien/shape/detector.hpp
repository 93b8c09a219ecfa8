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
  // A second cascade, searched (as it is, then padded) when `cascade` finds nothing in either
  // pass, before the turned passes; its boxes start from their own mapping (AsmModel::
  // fallback_box). Empty: none (models before 2026-12-17).
  std::string fallback_cascade;
  // The ratio of one window size to the next, and the windows a face needs to be kept (OpenCV's
  // scaleFactor and minNeighbors). 1.15 and 1 since 2026-12-22 (seventh session; models before
  // that store 1.1 and 3): a third less time and as many faces found, at the cost of more false
  // boxes, which the fitted shape's score rejects where every face is asked for
  // (docs/design-notes.md, "Finding the face").
  double scale_factor = 1.15;
  int min_neighbors = 1;
  // The search runs on a copy whose longer side is at most max_side_px: the cascade's cost is
  // mostly that copy's and its smallest faces' (on one core about 21 ms at 240 px for faces of
  // 30 px, 10-12 ms for faces of 48 px, whatever the photo's size). The passes look for faces of
  // min_size_px there (a fifth of the longer side) and more.
  int min_size_px = 48;
  int max_side_px = 240;
  // When no pass finds a face, the copy as it is (then padded) is searched once more for faces
  // down to this size (an eighth of the longer side; 0, or not below min_size_px: no such pass, as
  // in models before 2026-12-22 (sixth session), whose passes looked for faces of 30 px).
  int small_min_size_px = 30;
  // When the copy holds no face: it is searched again padded by this share of each side (its
  // edge replicated), for a face that fills the photo, its forehead or chin cut by the frame.
  double border = 0.15;
  // When that finds none either, the padded copy is searched turned by +roll_deg, then by
  // -roll_deg (0: not): faces tilted beyond what the cascade was trained on.
  double roll_deg = 20.0;
  void validate() const;
};

// A detected face: its box in the face's own upright frame (the box is axis-aligned there; its
// centre is the face's centre in the image) and the angle by which the face is turned in the image,
// in degrees, positive counter-clockwise on screen (cv::getRotationMatrix2D's sense).
struct FaceBox {
  FaceBox() = default;
  FaceBox(const cv::Rect2d& upright_box, double roll = 0.0)  // NOLINT: a plain box is upright
      : box(upright_box), roll_deg(roll) {}
  cv::Rect2d box;
  double roll_deg = 0.0;
  bool from_fallback = false;  // found by DetectorConfig::fallback_cascade
};

// The folder of OpenCV's cascades ($MIEN_CASCADE_DIR, else the opencv-data folder).
std::string cascade_dir();
std::string resolve_cascade_path(const std::string& name_or_path);

// Thread-safety: none. cv::CascadeClassifier keeps per-call state, so detect() is not const and
// a batch uses one detector per thread.
class FaceDetector {
 public:
  explicit FaceDetector(const DetectorConfig& config);
  // Faces in image coordinates, largest first. `gray` is 8-bit single channel. `past_first`: the
  // passes after the first cascade's upright ones only (the fallback cascade, then the turned
  // passes), as if the first had found nothing: a second opinion where its face looks wrong.
  std::vector<FaceBox> detect(const cv::Mat& gray, bool past_first = false);
  // Every face: detect()'s and, where it finds some, beside them the faces smaller than the
  // passes look for (down to small_min_size_px, in the copy as it is), each where no face
  // already found holds its centre. The large faces' boxes are detect()'s, in the convention the
  // model's box mapping was learned with.
  std::vector<FaceBox> detect_all_sizes(const cv::Mat& gray);
  const DetectorConfig& config() const { return config_; }

 private:
  std::vector<FaceBox> search(const cv::Mat& gray, bool past_first, bool all_sizes);
  // max_size_px 0: no largest size.
  std::vector<cv::Rect> run_cascade(cv::CascadeClassifier& cascade, const cv::Mat& image,
                                    int min_size_px, int max_size_px = 0);
  DetectorConfig config_;
  cv::CascadeClassifier cascade_, fallback_;
};

// Where the face's landmarks sit inside a box: the mean of (p - box centre) / box width.
struct BoxMapping {
  Shape mean_in_box;
  int n_samples = 0;
  double rms_error = 0.0;  // RMS of the training shapes' deviation from the mean, in box widths
  bool valid() const { return n_samples > 0 && !mean_in_box.empty(); }
};
enum class BoxSource { kDetector, kPoints };

// The mapping's mean shape in a box (turned with the box's roll), and a shape expressed in a box's
// upright frame, in box widths from its centre: place_in_box(m, b) inverts normalise_to_box(., b).
Shape place_in_box(const BoxMapping& mapping, const FaceBox& box);
Shape normalise_to_box(const Shape& s, const FaceBox& box);
// The box a .pts-derived start uses: the points' bounding box.
cv::Rect2d points_box(const Shape& s);
// The detection that belongs to the annotated face, if any: its centre within a quarter of the
// shape's box from the shape's centroid, its width within a factor 2 of the box's, and an
// intersection over union of at least 0.25; the best overlapping one. -1 if none.
int match_detection(const std::vector<FaceBox>& detections, const Shape& truth);

}  // namespace mien::shape
