#include "expression_data.hpp"

#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "mien/core/digest.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/core/parallel.hpp"
#include "mien/fap/fap_learn.hpp"
#include "mien/shape/landmark_io.hpp"
#include "mien/shape/landmarker.hpp"
#include "mien/shape/train.hpp"

namespace fs = std::filesystem;

namespace mien::cli {

std::vector<LoadedSample> load_expression_sets(const std::vector<std::string>& sets,
                                               fap::SetLayout layout, const shape::Scheme& scheme,
                                               const std::string& model_path, int threads,
                                               Progress& progress) {
  std::vector<LoadedSample> out;
  for (size_t s = 0; s < sets.size(); ++s) {
    for (auto& sample : fap::read_expression_set(sets[s], layout)) {
      if (sets.size() > 1) sample.subject = std::to_string(s + 1) + ":" + sample.subject;
      out.push_back({sample, std::nullopt, "", ""});
    }
  }
  std::vector<int> to_fit;
  for (size_t i = 0; i < out.size(); ++i) {
    LoadedSample& l = out[i];
    std::error_code ec;
    if (!fs::exists(l.sample.image, ec)) {
      l.skipped = "image not found";
      continue;
    }
    shape::ListEntry e{l.sample.image, l.sample.landmarks, std::nullopt};
    if (!l.sample.landmarks.empty() && !fs::exists(l.sample.landmarks, ec)) {
      l.skipped = "landmarks " + l.sample.landmarks + " not found";
      continue;
    }
    try {
      if (auto shape = shape::load_landmarks(e, scheme.n_points)) {
        l.shape = shape;
        l.source = "pts";
        if (l.sample.landmarks.empty())  // found beside the image: name it (overwrite checks)
          l.sample.landmarks = fs::path(l.sample.image).replace_extension(".pts").string();
        continue;
      }
    } catch (const std::exception& ex) {
      l.skipped = ex.what();
      continue;
    }
    to_fit.push_back(int(i));
  }
  if (to_fit.empty()) return out;

  const shape::AsmModel model = shape::load_model(model_path);
  if (model.scheme.name != scheme.name) {
    throw InvalidArgument(model_path + ": the model's scheme is " + model.scheme.name +
                          ", the tables' is " + scheme.name);
  }
  const int n_threads = resolve_threads(threads);
  std::vector<std::unique_ptr<shape::FaceDetector>> detectors(n_threads);
  parallel_for_progress(int(to_fit.size()), n_threads, "fitting landmarks", std::ref(progress),
                        [&](int k, int w) {
                          LoadedSample& l = out[to_fit[k]];
                          try {
                            const cv::Mat gray = read_image(l.sample.image, cv::IMREAD_GRAYSCALE);
                            if (!detectors[w])
                              detectors[w] = std::make_unique<shape::FaceDetector>(model.detector);
                            const auto r = shape::locate_landmarks(model, *detectors[w], gray);
                            if (!r.fit) {
                              l.skipped = "no face found";
                              return;
                            }
                            l.shape = r.fit->shape;
                            l.source = "fitted";
                          } catch (const std::exception& ex) {
                            l.skipped = ex.what();
                          }
                        });
  return out;
}

std::vector<fap::LabelledShape> labelled_shapes(const std::vector<LoadedSample>& samples) {
  std::vector<fap::LabelledShape> out;
  for (const auto& s : samples)
    if (s.shape) out.push_back({s.sample.subject, s.sample.expression, *s.shape});
  return out;
}

std::string samples_digest(const std::vector<LoadedSample>& samples) {
  std::ostringstream d;
  for (const auto& s : samples) {
    d << fs::path(s.sample.image).filename().string() << '|' << s.sample.subject << '|'
      << s.sample.expression << '|' << s.source << '\n';
  }
  return mien::fnv1a_hex(d.str());
}

std::string format_points(const std::vector<int>& points) {
  std::ostringstream out;
  for (size_t i = 0; i < points.size();) {
    size_t j = i;
    while (j + 1 < points.size() && points[j + 1] == points[j] + 1) ++j;
    if (!out.str().empty()) out << ", ";
    if (j > i + 1) {
      out << points[i] << "-" << points[j];
    } else {
      out << points[i];
      if (j == i + 1) out << ", " << points[j];
    }
    i = j + 1;
  }
  return out.str();
}

}  // namespace mien::cli
