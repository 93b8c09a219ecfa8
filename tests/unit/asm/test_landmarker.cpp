// Landmark location with its start-box rules, with the shipped model on the shipped sample face.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "mien/shape/landmarker.hpp"
#include "shipped.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

struct Fixture {
  const AsmModel& model = mien::test::shipped_model();
  cv::Mat gray = mien::test::sample_photo("astronaut.png", cv::IMREAD_GRAYSCALE);
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

TEST(Landmarker, LargestDetectionFitsAFaceInsideItsBox) {
  const Fixture& f = fixture();
  FaceDetector detector(f.model.detector);
  const LocateResult r = locate_landmarks(f.model, detector, f.gray);
  ASSERT_TRUE(r.fit) << r.failure;
  EXPECT_GE(r.n_faces, 1);
  EXPECT_EQ(r.fit->shape.size(), 68);
  const cv::Point2d c(r.fit->shape.centroid()(0), r.fit->shape.centroid()(1));
  EXPECT_TRUE(r.box.box.contains(c));
}

TEST(Landmarker, TruthBoxNeedsTheTruthAndStartsFromIt) {
  const Fixture& f = fixture();
  FaceDetector detector(f.model.detector);
  LocateOptions o;
  o.start = StartBox::kTruthBox;
  const LocateResult none = locate_landmarks(f.model, detector, f.gray, o);
  EXPECT_FALSE(none.fit);
  EXPECT_NE(none.failure.find("no landmarks"), std::string::npos);
  const Shape fitted = locate_landmarks(f.model, detector, f.gray).fit.value().shape;
  const LocateResult from_truth = locate_landmarks(f.model, detector, f.gray, o, fitted);
  ASSERT_TRUE(from_truth.fit);
  EXPECT_EQ(from_truth.n_faces, 0);  // the detector was not run
  EXPECT_EQ(from_truth.box.box, points_box(fitted));
  EXPECT_LT(mean_point_distance(from_truth.fit->shape, fitted), 5.0);
}

TEST(Landmarker, MatchingDetectionFailsForAFaceNoDetectionCovers) {
  const Fixture& f = fixture();
  FaceDetector detector(f.model.detector);
  LocateOptions o;
  o.start = StartBox::kMatchingDetection;
  const LocateResult far =
      locate_landmarks(f.model, detector, f.gray, o, mien::test::face68(1000, 1000));
  EXPECT_FALSE(far.fit);
  EXPECT_NE(far.failure.find("no detected face matches"), std::string::npos);
  const LocateResult no_truth = locate_landmarks(f.model, detector, f.gray, o);
  EXPECT_TRUE(no_truth.fit);  // without truth: the largest face
}

}  // namespace
