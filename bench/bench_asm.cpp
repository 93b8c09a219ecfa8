// Speed of the landmark stage: detection alone (on the sample and on the held-out HELEN photos),
// the search alone (per face, one core: the profile search and the cascade, on the sample and on
// 12 HELEN photos) and training per 100 HELEN images (the HELEN ones need MIEN_DATA).
// Run: build/bench/mien_bench_asm
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mien/shape/fit.hpp"
#include "mien/shape/landmarker.hpp"
#include "mien/shape/train.hpp"

using namespace mien::shape;

namespace {

const std::string kSource = MIEN_SOURCE_DIR;

struct Fixture {
  AsmModel model = load_model(kSource + "/models/asm_helen68.yml");
  cv::Mat gray = cv::imread(kSource + "/data/samples/astronaut.png", cv::IMREAD_GRAYSCALE);
  FaceBox box;
  Fixture() {  // the face's box as the landmarker chooses it (the detector's largest is a false
               // box on her suit, which the landmarker passes over)
    FaceDetector detector(model.detector);
    const LocateResult located = locate_landmarks(model, detector, gray);
    if (located.fit) box = located.box;
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// The detector on the sample as it is (0.26 MP) and enlarged to 1024 x 1024 (1.05 MP): its cost
// is mostly the reduced copy's, so it hardly grows with the photo; on 1024 x 1024 of noise,
// where no face is found and every pass runs (both cascades, padded, turned, the small faces');
// and on the sample reduced to 280 x 280 (0.078 MP, as Yale's photos), whose copy is the photo
// at 240 px: it costs about what the sample costs. One core: OpenCV's cascade would otherwise
// spread its scales over the cores.
void BM_Detect(benchmark::State& state) {
  const Fixture& f = fixture();
  FaceDetector detector(f.model.detector);
  cv::Mat image = f.gray;
  if (state.range(0) == 1) cv::resize(f.gray, image, cv::Size(1024, 1024), 0, 0, cv::INTER_CUBIC);
  if (state.range(0) == 3) cv::resize(f.gray, image, cv::Size(280, 280), 0, 0, cv::INTER_AREA);
  if (state.range(0) == 2) {
    image.create(1024, 1024, CV_8U);
    cv::RNG(1).fill(image, cv::RNG::UNIFORM, 0, 256);
  }
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  for (auto _ : state) benchmark::DoNotOptimize(detector.detect(image));
  cv::setNumThreads(threads);
  state.SetLabel(std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                 (state.range(0) == 2 ? " noise (" : " image (") +
                 std::to_string(image.total() / 1e6).substr(0, 4) + " MP), one core");
}
BENCHMARK(BM_Detect)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void BM_Fit(benchmark::State& state) {
  const Fixture& f = fixture();
  if (f.box.box.area() <= 0) {
    state.SkipWithError("no face detected in the sample");
    return;
  }
  // 0: profile search, robust shape fit; 1: profile search, classic fit; 2: the cascade;
  // 3: the cascade and its profile cost (start sizes tried only above a cost no fit reaches);
  // 4: the cascade from three start sizes (0.8, 1, 1.25), the lowest cost kept; 5: the cascade
  // run once (no restarts; 2-4 run it with the default restarts).
  FitOptions o;
  o.method = state.range(0) == 1 ? ShapeFitMethod::kClassic : ShapeFitMethod::kRobust;
  o.search = state.range(0) >= 2 ? SearchMethod::kCascade : SearchMethod::kProfile;
  if (state.range(0) >= 3) o.start_scales = {0.8, 1.25};
  if (state.range(0) == 3) o.start_scales_above = 1e6;
  if (state.range(0) == 5) o.start_scales.clear(), o.cascade_restarts = 0;
  if (o.search == SearchMethod::kCascade && f.model.cascade.empty()) {
    state.SkipWithError("the shipped model has no cascade");
    return;
  }
  const Shape start = initial_shape(f.model, f.box, BoxSource::kDetector);
  for (auto _ : state) benchmark::DoNotOptimize(fit(f.model, f.gray, start, o));
  const std::string starts = state.range(0) == 3   ? ", its profile cost"
                             : state.range(0) == 4 ? ", three start sizes"
                                                   : "";
  state.SetLabel(o.search == SearchMethod::kCascade
                     ? "search only, " + std::to_string(f.model.cascade.stages.size()) +
                           " cascade stages, " + std::to_string(o.cascade_restarts) + " restarts" +
                           starts
                     : std::string("search only, profile, ") + to_string(o.method) + " shape fit");
}
BENCHMARK(BM_Fit)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

// The shared data's HELEN training photos with their landmarks, in `entries`; false (the
// benchmark skipped) without MIEN_DATA.
bool helen_photos(benchmark::State& state, std::vector<ListEntry>& entries) {
  const char* data = std::getenv("MIEN_DATA");
  if (!data) {
    state.SkipWithError("MIEN_DATA unset");
    return false;
  }
  entries = scan_image_dir(std::string(data) + "/helen68/trainset");
  return true;
}

// The detector on the held-out HELEN split's photos (needs MIEN_DATA; scripts/split_helen.sh:
// every tenth of the sorted training photos, from the first; 0.2-1 MP), one core: its cost per
// photo and per megapixel of photo.
void BM_DetectHelen(benchmark::State& state) {
  std::vector<ListEntry> entries;
  if (!helen_photos(state, entries)) return;
  std::sort(entries.begin(), entries.end(),
            [](const ListEntry& a, const ListEntry& b) { return a.image < b.image; });
  std::vector<cv::Mat> photos;
  double megapixels = 0.0;
  for (size_t i = 0; i < entries.size(); i += 10) {
    cv::Mat gray = cv::imread(entries[i].image, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) continue;
    megapixels += gray.total() / 1e6;
    photos.push_back(gray);
  }
  FaceDetector detector(fixture().model.detector);
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  for (auto _ : state)
    for (const cv::Mat& photo : photos) benchmark::DoNotOptimize(detector.detect(photo));
  cv::setNumThreads(threads);
  state.counters["per_photo"] =
      benchmark::Counter(double(photos.size()), benchmark::Counter::kIsIterationInvariantRate |
                                                    benchmark::Counter::kInvert);
  state.counters["per_MP"] = benchmark::Counter(
      megapixels, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(std::to_string(photos.size()) + " HELEN photos, " +
                 std::to_string(megapixels).substr(0, 5) + " MP, one core");
}
BENCHMARK(BM_DetectHelen)->Unit(benchmark::kMillisecond);

// The fit on real photos (needs MIEN_DATA): 12 faces of the held-out HELEN split
// (scripts/split_helen.sh: every tenth of the sorted training photos, from the first), 0.3-1 MP,
// from their first detection. Their faces are larger than the sample's, so each frame reduces
// more pixels of the photo. 0: the cascade with its restarts; 1: and its profile cost.
void BM_FitHelen(benchmark::State& state) {
  std::vector<ListEntry> entries;
  if (!helen_photos(state, entries)) return;
  std::sort(entries.begin(), entries.end(),
            [](const ListEntry& a, const ListEntry& b) { return a.image < b.image; });
  const Fixture& f = fixture();
  FaceDetector detector(f.model.detector);
  std::vector<cv::Mat> photos;
  std::vector<Shape> starts;
  for (size_t i = 0; i < entries.size() && photos.size() < 12; i += 10) {
    cv::Mat gray = cv::imread(entries[i].image, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) continue;
    const LocateResult located = locate_landmarks(f.model, detector, gray);  // the face's box
    if (!located.fit) continue;
    photos.push_back(gray);
    starts.push_back(initial_shape(f.model, located.box, BoxSource::kDetector));
  }
  FitOptions o;
  o.search = SearchMethod::kCascade;
  if (state.range(0) == 1) o.start_scales = {0.8, 1.25}, o.start_scales_above = 1e6;
  for (auto _ : state)
    for (size_t i = 0; i < photos.size(); ++i)
      benchmark::DoNotOptimize(fit(f.model, photos[i], starts[i], o));
  state.counters["per_face"] =
      benchmark::Counter(double(photos.size()), benchmark::Counter::kIsIterationInvariantRate |
                                                    benchmark::Counter::kInvert);
  state.SetLabel(std::to_string(photos.size()) + " HELEN faces, " +
                 std::to_string(o.cascade_restarts) + " restarts" +
                 (state.range(0) == 1 ? ", its profile cost" : ""));
}
BENCHMARK(BM_FitHelen)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Train100(benchmark::State& state) {
  std::vector<ListEntry> entries;
  if (!helen_photos(state, entries)) return;
  entries.resize(100);
  TrainOptions o;
  o.learn_detector_box = state.range(0) != 0;
  o.threads = 1;
  const Scheme scheme = find_scheme("ibug68");
  for (auto _ : state) benchmark::DoNotOptimize(train(entries, scheme, o));
  state.SetLabel(o.learn_detector_box ? "100 images, with detector, 1 thread"
                                      : "100 images, no detector, 1 thread");
}
BENCHMARK(BM_Train100)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
