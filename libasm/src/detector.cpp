#include "mien/shape/detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <tuple>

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
  if (small_min_size_px != 0 && small_min_size_px < 8)
    throw InvalidArgument("DetectorConfig: small_min_size_px must be 0 or >= 8");
  if (max_side_px < 64) throw InvalidArgument("DetectorConfig: max_side_px must be >= 64");
  if (!(border >= 0.0 && border <= 1.0))
    throw InvalidArgument("DetectorConfig: border must be in [0, 1], got " +
                          std::to_string(border));
  if (!(roll_deg >= 0.0 && roll_deg <= 90.0)) {
    throw InvalidArgument("DetectorConfig: roll_deg must be in [0, 90], got " +
                          std::to_string(roll_deg));
  }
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
  if (!config_.fallback_cascade.empty()) {
    const std::string second = resolve_cascade_path(config_.fallback_cascade);
    if (!fallback_.load(second)) throw FormatError(second + ": not a readable OpenCV cascade");
  }
}

namespace {

// The 2x2 rotation of offsets by `deg` (cv::getRotationMatrix2D's sense: counter-clockwise on
// screen, where y points down).
cv::Matx22d turn(double deg) {
  const double a = deg * CV_PI / 180.0, c = std::cos(a), s = std::sin(a);
  return {c, s, -s, c};
}

}  // namespace

std::vector<cv::Rect> FaceDetector::run_cascade(cv::CascadeClassifier& cascade,
                                                const cv::Mat& image, int min_size_px,
                                                int max_size_px) {
  std::vector<cv::Rect> found;
  cascade.detectMultiScale(image, found, config_.scale_factor, config_.min_neighbors, 0,
                           cv::Size(min_size_px, min_size_px), cv::Size(max_size_px, max_size_px));
  return found;
}

std::vector<FaceBox> FaceDetector::detect(const cv::Mat& gray, bool past_first) {
  return search(gray, past_first, false);
}

std::vector<FaceBox> FaceDetector::detect_all_sizes(const cv::Mat& gray) {
  return search(gray, false, true);
}

std::vector<FaceBox> FaceDetector::search(const cv::Mat& gray, bool past_first, bool all_sizes) {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw InvalidArgument("FaceDetector::detect: needs a non-empty 8-bit grey image");
  }
  const int side = std::max(gray.cols, gray.rows);
  const double scale = side > config_.max_side_px ? double(config_.max_side_px) / side : 1.0;
  cv::Mat small, image;
  if (scale < 1.0) {
    cv::resize(gray, small, cv::Size(), scale, scale, cv::INTER_AREA);
  } else {
    small = gray;
  }
  cv::equalizeHist(small, image);  // of the photo alone: a replicated border would skew it
  std::vector<FaceBox> out;
  cv::Point2d pad(0, 0);  // of `image` in the detection copy's pixels
  bool fallback = false;  // the boxes kept come from the fallback cascade
  // Faces found in `image` turned by `angle` about `centre`, back in photo coordinates.
  const auto keep = [&](const std::vector<cv::Rect>& found, double angle, cv::Point2d centre) {
    const cv::Matx22d back = turn(-angle);
    for (const cv::Rect& r : found) {
      // A face upright in the image turned by `angle` is turned by -angle in the photo; its
      // centre goes back by the inverse turn.
      const cv::Vec2d c =
          back * cv::Vec2d(r.x + r.width / 2.0 - centre.x, r.y + r.height / 2.0 - centre.y);
      const double w = r.width / scale, h = r.height / scale;
      FaceBox face({(c[0] + centre.x - pad.x) / scale - w / 2,
                    (c[1] + centre.y - pad.y) / scale - h / 2, w, h},
                   angle == 0.0 ? 0.0 : -angle);
      face.from_fallback = fallback;
      out.push_back(face);
    }
  };
  // Each pass runs only when the ones before found nothing: the photo as it is; padded (a face
  // that fills the photo, cut by its frame); the same two with the fallback cascade; padded and
  // turned by +roll, then -roll (a tilted face). The first pass alone costs what the photo's
  // pixels cost.
  const cv::Mat plain = image;
  const int pad_x = int(std::lround(config_.border * image.cols));
  const int pad_y = int(std::lround(config_.border * image.rows));
  cv::Mat padded;  // made when a pass first needs it
  const auto padded_copy = [&]() -> const cv::Mat& {
    if (padded.empty())
      cv::copyMakeBorder(plain, padded, pad_y, pad_y, pad_x, pad_x, cv::BORDER_REPLICATE);
    return padded;
  };
  const int min_size_px = config_.min_size_px;
  const auto upright_passes = [&](cv::CascadeClassifier& cascade, int smallest_face) {
    pad = {0, 0};
    keep(run_cascade(cascade, plain, smallest_face), 0.0, {0, 0});
    if (out.empty() && config_.border > 0.0) {
      pad = {double(pad_x), double(pad_y)};
      keep(run_cascade(cascade, padded_copy(), smallest_face), 0.0, {0, 0});
    }
  };
  if (!past_first) upright_passes(cascade_, min_size_px);
  if (out.empty() && !config_.fallback_cascade.empty()) {
    fallback = true;
    upright_passes(fallback_, min_size_px);
    fallback = false;
  }
  if (out.empty() && config_.border > 0.0) {
    image = padded_copy();
    pad = {double(pad_x), double(pad_y)};
  }
  if (out.empty() && config_.roll_deg > 0.0) {
    const cv::Point2d centre(image.cols / 2.0, image.rows / 2.0);
    for (const double angle : {config_.roll_deg, -config_.roll_deg}) {
      cv::Mat turned;
      cv::warpAffine(image, turned, cv::getRotationMatrix2D(cv::Point2f(centre), angle, 1.0),
                     image.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      keep(run_cascade(cascade_, turned, min_size_px), angle, centre);
      if (!out.empty()) break;
    }
  }
  // A face smaller than the passes look for: searched last, as the photo is and then padded (a
  // small face at the frame's edge), since small faces cost the most windows (a face of a fifth
  // of the copy's side and more is found in a third of the time a search down to an eighth
  // takes).
  const int smallest = config_.small_min_size_px;
  if (smallest > 0 && smallest < min_size_px) {
    if (out.empty()) {
      upright_passes(cascade_, smallest);
    } else if (all_sizes) {
      // Every face: beside the passes' faces (their boxes as detect() gives them), the faces
      // below their size, each where no face already found holds its centre.
      const auto large_end = std::ptrdiff_t(out.size());
      pad = {0, 0};
      keep(run_cascade(cascade_, plain, smallest, min_size_px), 0.0, {0, 0});
      const auto inside_a_large_face = [&](const FaceBox& f) {
        const cv::Point2d c(f.box.x + f.box.width / 2, f.box.y + f.box.height / 2);
        return std::any_of(out.begin(), out.begin() + large_end,
                           [&](const FaceBox& l) { return l.box.contains(c); });
      };
      out.erase(std::remove_if(out.begin() + large_end, out.end(), inside_a_large_face), out.end());
    }
  }
  // Largest first; boxes of one size by position, since the cascade's threads hand its boxes
  // over in no fixed order (two faces of one size came out in either order from run to run).
  std::sort(out.begin(), out.end(), [](const FaceBox& a, const FaceBox& b) {
    return std::make_tuple(-a.box.area(), a.box.y, a.box.x, a.roll_deg) <
           std::make_tuple(-b.box.area(), b.box.y, b.box.x, b.roll_deg);
  });
  return out;
}

Shape place_in_box(const BoxMapping& m, const FaceBox& face) {
  if (!m.valid()) throw InvalidArgument("place_in_box: the box mapping is empty");
  const cv::Rect2d& box = face.box;
  if (!(box.width > 0 && box.height > 0)) throw InvalidArgument("place_in_box: empty box");
  const double cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  const cv::Matx22d r = turn(face.roll_deg);
  Points p(m.mean_in_box.size(), 2);
  for (int i = 0; i < m.mean_in_box.size(); ++i) {
    const cv::Vec2d d = r * cv::Vec2d(m.mean_in_box.x(i), m.mean_in_box.y(i)) * box.width;
    p(i, 0) = cx + d[0];
    p(i, 1) = cy + d[1];
  }
  return Shape(std::move(p));
}

Shape normalise_to_box(const Shape& s, const FaceBox& face) {
  const cv::Rect2d& box = face.box;
  const double cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  const cv::Matx22d r = turn(-face.roll_deg);
  Points p(s.size(), 2);
  for (int i = 0; i < s.size(); ++i) {
    const cv::Vec2d d = r * cv::Vec2d(s.x(i) - cx, s.y(i) - cy) / box.width;
    p(i, 0) = d[0];
    p(i, 1) = d[1];
  }
  return Shape(std::move(p));
}

cv::Rect2d points_box(const Shape& s) { return s.bounding_box(); }

int match_detection(const std::vector<FaceBox>& detections, const Shape& truth) {
  constexpr double kMinOverlap = 0.25;  // intersection over union with the points' box
  const cv::Rect2d tb = truth.bounding_box();
  const Eigen::RowVector2d c = truth.centroid();
  int best = -1;
  double best_overlap = 0.0;
  for (size_t i = 0; i < detections.size(); ++i) {
    const cv::Rect2d& d = detections[i].box;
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
