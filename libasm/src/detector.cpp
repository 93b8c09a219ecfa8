#include "mien/shape/detector.hpp"

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"

namespace fs = std::filesystem;

namespace mien::shape {

void DetectorConfig::validate() const {
  if (!(scale_factor > 1.0 && scale_factor < 2.0)) {
    throw InvalidArgument("DetectorConfig: scale_factor must be in (1, 2), got " +
                          std::to_string(scale_factor));
  }
  if (min_neighbors < 0) throw InvalidArgument("DetectorConfig: min_neighbors must be >= 0");
  if (min_size_px < 8) throw InvalidArgument("DetectorConfig: min_size_px must be >= 8");
  if (max_side_px < 64) throw InvalidArgument("DetectorConfig: max_side_px must be >= 64");
}

std::string cascade_dir() {
  if (const char* env = std::getenv("MIEN_CASCADE_DIR")) return env;
  return MIEN_CASCADE_DIR;
}

std::string resolve_cascade_path(const std::string& name) {
  if (fs::exists(name)) return name;
  const fs::path p = fs::path(cascade_dir()) / name;
  if (fs::exists(p)) return p.string();
  throw IoError(name + ": face detector cascade not found (looked in " + cascade_dir() +
                "; install the Debian package opencv-data)");
}

FaceDetector::FaceDetector(const DetectorConfig& config) : config_(config) {
  config_.validate();
  const std::string path = resolve_cascade_path(config_.cascade);
  if (!cascade_.load(path)) throw FormatError(path + ": not a readable OpenCV cascade");
}

std::vector<cv::Rect2d> FaceDetector::detect(const cv::Mat& gray) {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw InvalidArgument("FaceDetector::detect: needs a non-empty 8-bit grey image");
  }
  const int side = std::max(gray.cols, gray.rows);
  const double scale = side > config_.max_side_px ? double(config_.max_side_px) / side : 1.0;
  cv::Mat small;
  if (scale < 1.0) {
    cv::resize(gray, small, cv::Size(), scale, scale, cv::INTER_AREA);
  } else {
    small = gray;
  }
  cv::Mat eq;
  cv::equalizeHist(small, eq);
  std::vector<cv::Rect> found;
  cascade_.detectMultiScale(eq, found, config_.scale_factor, config_.min_neighbors, 0,
                            cv::Size(config_.min_size_px, config_.min_size_px));
  std::vector<cv::Rect2d> out;
  for (const auto& r : found) {
    out.emplace_back(r.x / scale, r.y / scale, r.width / scale, r.height / scale);
  }
  std::sort(out.begin(), out.end(),
            [](const cv::Rect2d& a, const cv::Rect2d& b) { return a.area() > b.area(); });
  return out;
}

Shape place_in_box(const BoxMapping& m, const cv::Rect2d& box) {
  if (!m.valid()) throw InvalidArgument("place_in_box: the box mapping is empty");
  if (!(box.width > 0 && box.height > 0)) throw InvalidArgument("place_in_box: empty box");
  const double cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  Points p = m.mean_in_box.points() * box.width;
  p.col(0).array() += cx;
  p.col(1).array() += cy;
  return Shape(std::move(p));
}

Shape normalise_to_box(const Shape& s, const cv::Rect2d& box) {
  const double cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  Points p = s.points();
  p.col(0).array() -= cx;
  p.col(1).array() -= cy;
  return Shape(Points(p / box.width));
}

cv::Rect2d points_box(const Shape& s) { return s.bounding_box(); }

int match_detection(const std::vector<cv::Rect2d>& detections, const Shape& truth) {
  constexpr double kMinOverlap = 0.25;  // intersection over union with the points' box
  const cv::Rect2d tb = truth.bounding_box();
  const Eigen::RowVector2d c = truth.centroid();
  int best = -1;
  double best_overlap = 0.0;
  for (size_t i = 0; i < detections.size(); ++i) {
    const cv::Rect2d& d = detections[i];
    const double dcx = d.x + d.width / 2, dcy = d.y + d.height / 2;
    const bool centred =
        std::abs(dcx - c(0)) < tb.width / 2 && std::abs(dcy - c(1)) < tb.height / 2;
    const double ratio = d.width / std::max(tb.width, 1.0);
    if (!centred || ratio < 0.5 || ratio > 2.0) continue;
    const double overlap = (d & tb).area() / std::max((d | tb).area(), 1e-9);
    if (overlap > std::max(best_overlap, kMinOverlap)) {
      best_overlap = overlap;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace mien::shape
