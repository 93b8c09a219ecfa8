#include "mien/fap/labelled_set.hpp"

#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "mien/core/digest.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "mien/core/parallel.hpp"
#include "mien/shape/landmark_io.hpp"
#include "mien/shape/landmarker.hpp"

namespace fs = std::filesystem;

namespace mien::fap {
namespace {

// The landmarks the sample brings (manifest or .pts beside the image); false when it has none
// and must be fitted. Sets `skipped` for a sample that cannot be used at all.
bool given_landmarks(LoadedSample& l, const shape::Scheme& scheme) {
  std::error_code ec;
  if (!fs::exists(l.sample.image, ec)) {
    l.skipped = "image not found";
    return true;
  }
  if (!l.sample.landmarks.empty() && !fs::exists(l.sample.landmarks, ec)) {
    l.skipped = "landmarks " + l.sample.landmarks + " not found";
    return true;
  }
  try {
    const shape::ListEntry e{l.sample.image, l.sample.landmarks, std::nullopt, ""};
    if (auto found = shape::load_landmarks(e, scheme.n_points)) {
      l.shape = found;
      l.source = "pts";
      if (l.sample.landmarks.empty())  // found beside the image: name it (overwrite checks)
        l.sample.landmarks = fs::path(l.sample.image).replace_extension(".pts").string();
      return true;
    }
  } catch (const std::exception& ex) {
    l.skipped = ex.what();
    return true;
  }
  return false;
}

void fit_landmarks(std::vector<LoadedSample>& out, const std::vector<int>& to_fit,
                   const shape::Scheme& scheme, const std::string& model_path, int threads,
                   const ProgressFn& progress) {
  const shape::AsmModel model = shape::load_model(model_path);
  if (model.scheme.name != scheme.name) {
    throw InvalidArgument(model_path + ": the model's scheme is " + model.scheme.name +
                          ", the tables' is " + scheme.name);
  }
  const int n_threads = resolve_threads(threads);
  std::vector<std::unique_ptr<shape::FaceDetector>> detectors(n_threads);
  parallel_for_progress(int(to_fit.size()), n_threads, "fitting landmarks", progress,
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
}

}  // namespace

std::vector<LoadedSample> load_expression_sets(const std::vector<std::string>& sets,
                                               SetLayout layout, const shape::Scheme& scheme,
                                               const std::string& model_path, int threads,
                                               const ProgressFn& progress,
                                               const std::string& pattern) {
  std::vector<LoadedSample> out;
  for (size_t s = 0; s < sets.size(); ++s) {
    for (auto& sample : read_expression_set(sets[s], layout, pattern)) {
      if (sets.size() > 1) sample.subject = std::to_string(s + 1) + ":" + sample.subject;
      out.push_back({sample, std::nullopt, "", ""});
    }
  }
  std::vector<int> to_fit;
  for (size_t i = 0; i < out.size(); ++i)
    if (!given_landmarks(out[i], scheme)) to_fit.push_back(int(i));
  if (!to_fit.empty()) fit_landmarks(out, to_fit, scheme, model_path, threads, progress);
  return out;
}

std::vector<TexturePhoto> texture_photos(const std::vector<LoadedSample>& samples, int threads) {
  std::vector<const LoadedSample*> usable;
  for (const auto& s : samples)
    if (s.shape) usable.push_back(&s);
  std::vector<TexturePhoto> out(usable.size());
  parallel_for(int(usable.size()), resolve_threads(threads), [&](int i) {
    const LoadedSample& s = *usable[i];
    out[i] = {s.sample.subject, s.sample.expression, read_image(s.sample.image, cv::IMREAD_COLOR),
              *s.shape};
  });
  return out;
}

std::vector<LabelledShape> labelled_shapes(const std::vector<LoadedSample>& samples) {
  std::vector<LabelledShape> out;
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
  return fnv1a_hex(d.str());
}

}  // namespace mien::fap
