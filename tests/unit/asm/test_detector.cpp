// The real Haar cascade (opencv-data) on the shipped public-domain sample face.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"
#include "mien/shape/detector.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

const std::string kSample = std::string(MIEN_SOURCE_DIR) + "/data/samples/astronaut.png";

cv::Point2d centre(const FaceBox& f) {
  return {f.box.x + f.box.width / 2, f.box.y + f.box.height / 2};
}

// The settings of models before 2026-12-22 (seventh session): finer scale steps, and three
// windows a face, so fewer false boxes: the cases below were chosen with them.
DetectorConfig strict_config() {
  DetectorConfig c;
  c.scale_factor = 1.1;
  c.min_neighbors = 3;
  return c;
}

// The astronaut's face is in the upper middle of the 512x512 photo, upright.
bool on_the_sample_face(const FaceBox& f) {
  const cv::Point2d c = centre(f);
  return c.x > 120 && c.x < 320 && c.y < 260 && f.roll_deg == 0.0;
}

TEST(Detector, FindsTheSampleFaceAndNothingOnAFlatImage) {
  const cv::Mat gray = cv::imread(kSample, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(gray.empty());
  for (const DetectorConfig& config : {DetectorConfig{}, strict_config()}) {
    FaceDetector detector(config);
    const auto faces = detector.detect(gray);
    ASSERT_GE(faces.size(), 1u);
    for (size_t i = 1; i < faces.size(); ++i)
      EXPECT_GE(faces[i - 1].box.area(), faces[i].box.area());
    EXPECT_TRUE(std::any_of(faces.begin(), faces.end(), on_the_sample_face));
    EXPECT_TRUE(detector.detect(cv::Mat(300, 300, CV_8U, cv::Scalar(128))).empty());
  }
  // The strict settings find her face alone; the defaults also a larger false box on her suit,
  // which the fitted shape's score passes over (Landmarker.ALargerBoxThatFitsLikeNoFace...).
  const auto strict = FaceDetector(strict_config()).detect(gray);
  ASSERT_EQ(strict.size(), 1u);
  EXPECT_TRUE(on_the_sample_face(strict[0]));
}

// The photo turned about the face's centre by `deg` (counter-clockwise on screen).
cv::Mat turned(const cv::Mat& gray, cv::Point2d about, double deg) {
  cv::Mat out;
  cv::warpAffine(gray, out, cv::getRotationMatrix2D(cv::Point2f(about), deg, 1.0), gray.size(),
                 cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

TEST(Detector, ATiltedFaceIsFoundTurnedWithItsRoll) {
  const cv::Mat gray = cv::imread(kSample, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(gray.empty());
  // The strict settings: the defaults' upright pass finds false boxes in the turned photo, and
  // the turned pass is then reached through the landmarker's second opinion.
  DetectorConfig upright_only = strict_config();
  upright_only.roll_deg = 0.0;
  const auto upright = FaceDetector(upright_only).detect(gray);
  ASSERT_FALSE(upright.empty());
  const cv::Point2d face = centre(upright[0]);
  FaceDetector detector{strict_config()};
  for (const double deg : {30.0, -30.0}) {
    const cv::Mat tilted = turned(gray, face, deg);
    // Beyond what the cascade was trained on: upright, the face is not found where it is.
    for (const FaceBox& f : FaceDetector(upright_only).detect(tilted))
      EXPECT_GT(cv::norm(centre(f) - face), 0.25 * upright[0].box.width) << deg;
    const auto faces = detector.detect(tilted);
    ASSERT_FALSE(faces.empty()) << deg;
    EXPECT_LT(cv::norm(centre(faces[0]) - face), 0.15 * upright[0].box.width) << deg;
    // Found in the image turned back by the configured roll: the face's own turn has its sign.
    EXPECT_EQ(faces[0].roll_deg, deg > 0 ? 20.0 : -20.0);
  }
}

TEST(Detector, AFaceCutByTheFrameIsFoundInThePaddedImage) {
  const cv::Mat gray = cv::imread(kSample, cv::IMREAD_GRAYSCALE);
  // Faces of 30 px and more in every pass (the settings of models before the small faces' pass),
  // strict: the sample's face box is then the one the cut below was chosen for.
  DetectorConfig padded = strict_config();
  padded.min_size_px = 30;
  padded.small_min_size_px = 0;
  DetectorConfig plain = padded;
  plain.border = 0.0;
  plain.roll_deg = 0.0;
  const auto whole = FaceDetector(plain).detect(gray);
  ASSERT_FALSE(whole.empty());
  // The photo cut inside the face's box, 0.12 of it on each side: forehead, cheeks and chin
  // touch the frame. Without the border the cascade finds nothing there; padded, the face.
  const cv::Rect2d b = whole[0].box;
  const cv::Rect cut(int(b.x + 0.12 * b.width), int(b.y + 0.12 * b.height), int(0.76 * b.width),
                     int(0.76 * b.height));
  const cv::Mat face_only = gray(cut).clone();
  EXPECT_TRUE(FaceDetector(plain).detect(face_only).empty());
  const auto faces = FaceDetector(padded).detect(face_only);
  ASSERT_FALSE(faces.empty());
  const cv::Point2d expected = centre(whole[0]) - cv::Point2d(cut.x, cut.y);
  EXPECT_LT(cv::norm(centre(faces[0]) - expected), 0.15 * b.width);
  EXPECT_NEAR(faces[0].box.width, b.width, 0.25 * b.width);
  EXPECT_EQ(faces[0].roll_deg, 0.0);
}

TEST(Detector, AFaceTheFirstCascadeMissesIsFoundByTheFallback) {
  const cv::Mat gray = cv::imread(kSample, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(gray.empty());
  const auto human = FaceDetector(DetectorConfig{}).detect(gray);
  ASSERT_FALSE(human.empty());
  EXPECT_FALSE(human[0].from_fallback);
  // A cascade for cats finds no face in the astronaut's photo, in any of its passes.
  DetectorConfig cat;
  cat.cascade = "haarcascade_frontalcatface.xml";
  EXPECT_TRUE(FaceDetector(cat).detect(gray).empty());
  // With the human face cascade as its fallback, the face is found, marked as the fallback's.
  cat.fallback_cascade = DetectorConfig{}.cascade;
  const auto faces = FaceDetector(cat).detect(gray);
  ASSERT_EQ(faces.size(), human.size());
  EXPECT_TRUE(faces[0].from_fallback);
  EXPECT_EQ(faces[0].box, human[0].box);
  EXPECT_EQ(faces[0].roll_deg, 0.0);
  // Where the first cascade finds the face, the fallback is not searched.
  DetectorConfig both;
  both.fallback_cascade = "haarcascade_frontalcatface.xml";
  const auto first = FaceDetector(both).detect(gray);
  ASSERT_FALSE(first.empty());
  EXPECT_FALSE(first[0].from_fallback);
  DetectorConfig missing;
  missing.fallback_cascade = "no_such_cascade.xml";
  EXPECT_THROW(FaceDetector{missing}, mien::IoError);
}

TEST(Detector, ASecondOpinionSearchesOnlyThePassesAfterTheFirstCascade) {
  const cv::Mat gray = cv::imread(kSample, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(gray.empty());
  DetectorConfig two;
  two.fallback_cascade = "haarcascade_frontalface_default.xml";
  const auto first = FaceDetector(two).detect(gray);
  ASSERT_FALSE(first.empty());
  EXPECT_FALSE(first[0].from_fallback);
  // Past the first cascade: the fallback's boxes, as if the first had found nothing.
  const auto later = FaceDetector(two).detect(gray, true);
  ASSERT_FALSE(later.empty());
  EXPECT_TRUE(later[0].from_fallback);
  DetectorConfig only_fallback;
  only_fallback.cascade = two.fallback_cascade;
  const auto alone = FaceDetector(only_fallback).detect(gray);
  ASSERT_EQ(alone.size(), later.size());
  EXPECT_EQ(alone[0].box, later[0].box);
  // Without a fallback (nor the small faces' pass) only the turned passes remain: whatever they
  // find is turned.
  DetectorConfig turned_only;
  turned_only.small_min_size_px = 0;
  for (const auto& f : FaceDetector(turned_only).detect(gray, true)) EXPECT_NE(f.roll_deg, 0.0);
}

// The shipped London face (1024 x 1024, frontal), grey.
cv::Mat london_sample() {
  return cv::imread(std::string(MIEN_SOURCE_DIR) + "/data/samples/london_010_neutral.jpg",
                    cv::IMREAD_GRAYSCALE);
}

TEST(Detector, AFaceSmallerThanThePassesLookForIsFoundByTheLastPass) {
  // The London face is 91 px wide in the 240 px copy.
  const cv::Mat gray = london_sample();
  ASSERT_FALSE(gray.empty());
  const auto alone = FaceDetector(DetectorConfig{}).detect(gray);
  ASSERT_FALSE(alone.empty());
  // The photo in the corner of a canvas twice its size (the photo enlarged and blurred beyond
  // any face, so that the copy's histogram stays a photo's): the face is about 48 px wide there.
  cv::Mat canvas;
  cv::resize(gray, canvas, gray.size() * 2, 0, 0, cv::INTER_LINEAR);
  cv::GaussianBlur(canvas, canvas, cv::Size(), 25);
  gray.copyTo(canvas(cv::Rect(0, 0, gray.cols, gray.rows)));
  DetectorConfig large_only;
  large_only.min_size_px = 64;
  large_only.small_min_size_px = 0;
  EXPECT_TRUE(FaceDetector(large_only).detect(canvas).empty());
  DetectorConfig with_small = large_only;
  with_small.small_min_size_px = 30;
  const auto faces = FaceDetector(with_small).detect(canvas);
  ASSERT_FALSE(faces.empty());
  // The same face as in the photo alone, within 3 pixels of the canvas's copy and a quarter of
  // its width.
  EXPECT_LT(cv::norm(centre(faces[0]) - centre(alone[0])), 3 * canvas.cols / 240.0);
  EXPECT_NEAR(faces[0].box.width, alone[0].box.width, 0.25 * alone[0].box.width);
  EXPECT_EQ(faces[0].roll_deg, 0.0);
  // Where a pass finds the face, the last pass does not run: the boxes are the passes' own.
  const auto large = FaceDetector(large_only).detect(gray);
  const auto large_with_small = FaceDetector(with_small).detect(gray);
  ASSERT_FALSE(large.empty());
  ASSERT_EQ(large.size(), large_with_small.size());
  EXPECT_EQ(large[0].box, large_with_small[0].box);
}

TEST(Detector, ASmallFaceCutByTheFrameIsFoundByTheLastPassPadded) {
  const cv::Mat gray = london_sample();
  ASSERT_FALSE(gray.empty());
  const auto alone = FaceDetector(DetectorConfig{}).detect(gray);
  ASSERT_FALSE(alone.empty());
  // The photo cut a tenth of the face's box inside its top and left sides, in the corner of a
  // canvas 3.4 times the cut's side (the photo reduced to 4 x 4 and enlarged: no structure): the
  // face, cut by the frame, is about 41 px wide in the copy.
  const cv::Rect2d b = alone[0].box;
  const cv::Point origin(int(b.x + 0.1 * b.width), int(b.y + 0.1 * b.height));
  const cv::Mat cut = gray(cv::Rect(origin, gray.size() - cv::Size(origin)));
  const int side = int(3.4 * std::max(cut.cols, cut.rows));
  cv::Mat tiny, canvas;
  cv::resize(gray, tiny, cv::Size(4, 4), 0, 0, cv::INTER_AREA);
  cv::resize(tiny, canvas, cv::Size(side, side), 0, 0, cv::INTER_CUBIC);
  cut.copyTo(canvas(cv::Rect(0, 0, cut.cols, cut.rows)));
  DetectorConfig no_small;
  no_small.small_min_size_px = 0;
  EXPECT_TRUE(FaceDetector(no_small).detect(canvas).empty());
  const auto faces = FaceDetector(DetectorConfig{}).detect(canvas);
  ASSERT_EQ(faces.size(), 1u);
  const cv::Point2d expected = centre(alone[0]) - cv::Point2d(origin);
  EXPECT_LT(cv::norm(centre(faces[0]) - expected), 0.15 * b.width);
  EXPECT_NEAR(faces[0].box.width, b.width, 0.25 * b.width);
  EXPECT_LT(std::min(faces[0].box.x, faces[0].box.y), 0.0);  // beyond the frame: from the padding
}

TEST(Detector, EveryFaceSizeIsSearchedWhenAllFacesAreAsked) {
  const cv::Mat gray = london_sample();
  ASSERT_FALSE(gray.empty());
  // The photo and beside it the same face at 0.6 of its size, on the photo enlarged and blurred:
  // in the 240 px copy the faces are about 60 and 36 px wide.
  const int small_side = int(0.6 * gray.cols);
  cv::Mat canvas;
  cv::resize(gray, canvas, cv::Size(gray.cols + small_side, gray.rows), 0, 0, cv::INTER_LINEAR);
  cv::GaussianBlur(canvas, canvas, cv::Size(), 25);
  gray.copyTo(canvas(cv::Rect(0, 0, gray.cols, gray.rows)));
  cv::resize(gray, canvas(cv::Rect(gray.cols, 0, small_side, small_side)),
             cv::Size(small_side, small_side), 0, 0, cv::INTER_AREA);
  DetectorConfig config;
  config.min_size_px = 48;
  config.small_min_size_px = 30;
  FaceDetector detector(config);
  const auto largest = detector.detect(canvas);
  ASSERT_EQ(largest.size(), 1u);  // the large face found, so the small faces' pass never runs
  EXPECT_LT(centre(largest[0]).x, gray.cols);
  const auto every = detector.detect_all_sizes(canvas);
  ASSERT_EQ(every.size(), 2u);
  EXPECT_LT(centre(every[0]).x, gray.cols);  // largest first
  EXPECT_EQ(every[0].box, largest[0].box);   // in the convention the model was trained with
  EXPECT_GT(centre(every[1]).x, gray.cols);
  EXPECT_LT(centre(every[1]).y, small_side);
}

TEST(Detector, BadSettingsAndMissingCascadesAreRefused) {
  DetectorConfig c;
  c.scale_factor = 3.0;
  EXPECT_THROW(c.validate(), mien::InvalidArgument);
  DetectorConfig border;
  border.border = -0.1;
  EXPECT_THROW(border.validate(), mien::InvalidArgument);
  DetectorConfig roll;
  roll.roll_deg = std::nan("");
  EXPECT_THROW(roll.validate(), mien::InvalidArgument);
  DetectorConfig small;
  small.small_min_size_px = 4;
  EXPECT_THROW(small.validate(), mien::InvalidArgument);
  DetectorConfig missing;
  missing.cascade = "no_such_cascade.xml";
  EXPECT_THROW(FaceDetector{missing}, std::exception);
}

TEST(Detector, MatchDetectionPicksTheBoxOfTheAnnotatedFace) {
  const Shape face = mien::test::face68(200, 200);
  const cv::Rect2d own = points_box(face);
  const std::vector<FaceBox> boxes = {cv::Rect2d(500, 500, 80, 80), own,
                                      cv::Rect2d(own.x + 10, own.y, 20, 20)};
  EXPECT_EQ(match_detection(boxes, face), 1);
  EXPECT_EQ(match_detection({cv::Rect2d(500, 500, 80, 80)}, face), -1);
}

TEST(Detector, BoxMappingPlacesTheMeanShapeBackAtAnyRoll) {
  const Shape face = mien::test::face68(200, 200);
  for (const double roll : {0.0, 20.0, -35.0}) {
    const FaceBox box(cv::Rect2d(120, 110, 160, 170), roll);
    BoxMapping m;
    m.mean_in_box = normalise_to_box(face, box);
    m.n_samples = 1;
    EXPECT_LT(mean_point_distance(place_in_box(m, box), face), 1e-9) << roll;
  }
  // A point a tenth of the box right of the centre, in a box turned 90 degrees counter-clockwise
  // on screen, lands a tenth of the box above the centre (image y points down).
  BoxMapping one;
  one.mean_in_box = Shape(Points((Points(1, 2) << 0.1, 0.0).finished()));
  one.n_samples = 1;
  const Shape placed = place_in_box(one, FaceBox(cv::Rect2d(0, 0, 100, 100), 90.0));
  EXPECT_NEAR(placed.x(0), 50.0, 1e-9);
  EXPECT_NEAR(placed.y(0), 40.0, 1e-9);
}

}  // namespace
