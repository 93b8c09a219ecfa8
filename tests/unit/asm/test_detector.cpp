// The real Haar cascade (opencv-data) on the shipped public-domain sample face.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "mien/core/error.hpp"
#include "mien/shape/detector.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

const std::string kSample = std::string(MIEN_SOURCE_DIR) + "/data/samples/astronaut.png";

TEST(Detector, FindsTheSampleFaceAndNothingOnAFlatImage) {
  FaceDetector detector{DetectorConfig{}};
  const cv::Mat gray = cv::imread(kSample, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(gray.empty());
  const auto faces = detector.detect(gray);
  ASSERT_GE(faces.size(), 1u);
  for (size_t i = 1; i < faces.size(); ++i) EXPECT_GE(faces[i - 1].area(), faces[i].area());
  // The astronaut's face is in the upper middle of the 512x512 photo.
  const cv::Point2d c(faces[0].x + faces[0].width / 2, faces[0].y + faces[0].height / 2);
  EXPECT_GT(c.x, 120);
  EXPECT_LT(c.x, 320);
  EXPECT_LT(c.y, 260);
  EXPECT_TRUE(detector.detect(cv::Mat(300, 300, CV_8U, cv::Scalar(128))).empty());
}

TEST(Detector, BadSettingsAndMissingCascadesAreRefused) {
  DetectorConfig c;
  c.scale_factor = 3.0;
  EXPECT_THROW(c.validate(), mien::InvalidArgument);
  DetectorConfig missing;
  missing.cascade = "no_such_cascade.xml";
  EXPECT_THROW(FaceDetector{missing}, std::exception);
}

TEST(Detector, MatchDetectionPicksTheBoxOfTheAnnotatedFace) {
  const Shape face = mien::test::face68(200, 200);
  const cv::Rect2d own = points_box(face);
  const std::vector<cv::Rect2d> boxes = {{500, 500, 80, 80}, own, {own.x + 10, own.y, 20, 20}};
  EXPECT_EQ(match_detection(boxes, face), 1);
  EXPECT_EQ(match_detection({{500, 500, 80, 80}}, face), -1);
}

TEST(Detector, BoxMappingPlacesTheMeanShapeBack) {
  const Shape face = mien::test::face68(200, 200);
  const cv::Rect2d box(120, 110, 160, 170);
  BoxMapping m;
  m.mean_in_box = normalise_to_box(face, box);
  m.n_samples = 1;
  EXPECT_LT(mean_point_distance(place_in_box(m, box), face), 1e-9);
}

}  // namespace
