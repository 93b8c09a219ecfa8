#include "mien/shape/landmarker.hpp"

namespace mien::shape {

LocateResult locate_landmarks(const AsmModel& model, const FaceDetector& detector,
                              const cv::Mat& gray, const FitOptions& options) {
  LocateResult r;
  const auto faces = detector.detect(gray);
  r.n_faces = int(faces.size());
  if (faces.empty()) return r;
  r.box = faces.front();  // largest first
  r.fit = fit(model, gray, initial_shape(model, r.box, BoxSource::kDetector), options);
  return r;
}

}  // namespace mien::shape
