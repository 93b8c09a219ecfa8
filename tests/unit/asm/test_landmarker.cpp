// Landmark location with its start-box rules, with the shipped model on the shipped sample face.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "mien/shape/descriptor.hpp"
#include "mien/shape/landmarker.hpp"
#include "mien/shape/working_frame.hpp"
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

// The shipped detector finds a box on the astronaut's suit larger than her face; its fit looks
// like no face (profile cost above reject_above), so the next box, her face, is fitted and kept.
// Without the rejection the suit's fit is kept. In every face's search the suit's boxes go.
TEST(Landmarker, ALargerBoxThatFitsLikeNoFaceIsPassedOver) {
  const Fixture& f = fixture();
  FaceDetector detector(f.model.detector);
  const std::vector<FaceBox> boxes = detector.detect(f.gray);
  ASSERT_GE(boxes.size(), 2u) << "the case this test was written for: the shipped model's "
                                 "detector finds a false box on the suit";
  const auto on_her_face = [](const Shape& s) {  // the upper middle of the 512x512 photo
    return s.centroid()(0) > 120 && s.centroid()(0) < 320 && s.centroid()(1) < 260;
  };
  LocateOptions keep_first;
  keep_first.reject_above = 0.0;
  keep_first.second_opinion_above = 0.0;
  const LocateResult first = locate_landmarks(f.model, detector, f.gray, keep_first);
  ASSERT_TRUE(first.fit);
  EXPECT_FALSE(on_her_face(first.fit->shape));
  // Judged by its shape before the cascade's local stages: refined, its points pulled onto the
  // suit's edges, it would cost less (1.41, 2026-12-24).
  ASSERT_EQ(first.fit->before_local.size(), f.model.n_points());
  EXPECT_GT(profile_cost(f.model, f.gray, *first.fit), LocateOptions{}.reject_above);
  const LocateResult r = locate_landmarks(f.model, detector, f.gray);
  ASSERT_TRUE(r.fit);
  EXPECT_TRUE(on_her_face(r.fit->shape));
  EXPECT_EQ(r.rejected, 1);
  EXPECT_LE(r.fit->profile_cost, LocateOptions{}.reject_above);
  int dropped = -1;
  const std::vector<LocateResult> every =
      locate_every_face(f.model, detector, f.gray, {}, &dropped);
  ASSERT_EQ(every.size(), 1u);
  EXPECT_TRUE(on_her_face(every[0].fit->shape));
  EXPECT_EQ(dropped, int(detector.detect_all_sizes(f.gray).size()) - 1);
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

// A second opinion is asked only above its cost; the fit kept never costs more than the first.
TEST(Landmarker, ASecondOpinionIsAskedAboveItsCostAndKeepsTheCheaperFit) {
  const Fixture& f = fixture();
  FaceDetector detector(f.model.detector);
  const LocateResult plain = locate_landmarks(f.model, detector, f.gray);
  ASSERT_TRUE(plain.fit);
  const double cost = plain.fit->profile_cost;  // from the fit's source (below)
  ASSERT_TRUE(std::isfinite(cost));
  LocateOptions o;
  o.second_opinion_above = 2 * cost;  // the face looks like a face: no second opinion
  const LocateResult trusted = locate_landmarks(f.model, detector, f.gray, o);
  EXPECT_FALSE(trusted.second_opinion);
  EXPECT_EQ(mean_point_distance(trusted.fit->shape, plain.fit->shape), 0.0);
  EXPECT_EQ(trusted.fit->profile_cost, cost);
  o.second_opinion_above = 0.5 * cost;  // asked: the later passes are searched
  const LocateResult asked = locate_landmarks(f.model, detector, f.gray, o);
  EXPECT_TRUE(asked.second_opinion);
  ASSERT_TRUE(asked.fit);
  EXPECT_LE(asked.fit->profile_cost, cost);
  // A face the first cascade matches to no detection may be found by the later passes; one far
  // from any face is still refused.
  o.start = StartBox::kMatchingDetection;
  const LocateResult far =
      locate_landmarks(f.model, detector, f.gray, o, mien::test::face68(1000, 1000));
  EXPECT_FALSE(far.fit);
  EXPECT_TRUE(far.second_opinion);
}

}  // namespace

namespace {

TEST(Landmarker, TheProfileCostIsLowestOnTheFace) {
  const Fixture& f = fixture();
  FaceDetector detector(f.model.detector);
  const Shape fitted = locate_landmarks(f.model, detector, f.gray).fit.value().shape;
  const double on_face = profile_cost(f.model, f.gray, fitted);
  const double eyes = cv::norm(fitted.point(36) - fitted.point(45));
  // The same shape a third of the eye distance off in any direction looks less like a face.
  for (const cv::Point2d d :
       {cv::Point2d(1, 0), cv::Point2d(-1, 0), cv::Point2d(0, 1), cv::Point2d(0, -1)}) {
    Points moved = fitted.points();
    moved.col(0).array() += d.x * eyes / 3;
    moved.col(1).array() += d.y * eyes / 3;
    EXPECT_GT(profile_cost(f.model, f.gray, Shape(moved)), 1.2 * on_face) << d;
  }
}

// The cost prepares its features only around the points; it is the cost of the whole crop's
// features, to the bit, for the fitted face and for shapes near the crop's edges.
TEST(Landmarker, TheProfileCostIsTheWholeCropsCost) {
  const Fixture& f = fixture();
  FaceDetector detector(f.model.detector);
  const Shape fitted = locate_landmarks(f.model, detector, f.gray).fit.value().shape;
  const ProfileModel& pm = f.model.profiles;
  const auto whole_crop_cost = [&](const Shape& s) {
    const double roll = pm.options.upright ? eye_roll(s, f.model.scheme) : 0.0;
    const WorkingFrame frame = make_working_frame(f.gray, s, pm.options.face_rms_px, roll);
    const Descriptor& kind = descriptor(pm.options.kind);
    const FeatureImage features = kind.prepare(frame.image, pm.options.half_length);
    Eigen::MatrixXd rows;
    kind.sample(features, frame.to_working(s), f.model.scheme, pm.options.half_length, rows);
    std::vector<double> costs(rows.rows());
    for (int p = 0; p < rows.rows(); ++p)
      costs[p] = pm.models[0][p].mahalanobis(rows.row(p).transpose()) / double(rows.cols());
    std::nth_element(costs.begin(), costs.begin() + costs.size() / 2, costs.end());
    return costs[costs.size() / 2];
  };
  EXPECT_EQ(profile_cost(f.model, f.gray, fitted), whole_crop_cost(fitted));
  // Moved to the photo's corner, half of the face off it: the crop and its border are cut.
  Points corner = fitted.points();
  corner.col(0).array() -= fitted.centroid()(0);
  corner.col(1).array() -= fitted.centroid()(1);
  EXPECT_EQ(profile_cost(f.model, f.gray, Shape(corner)), whole_crop_cost(Shape(corner)));
}

// A cascade fit keeps the photo it reduced for its stages; its profile cost is sampled from it
// (no second reduction of the photo) and comes within a stated share of the photo's own: the
// source was smoothed for the run's scale, not the final shape's (on the 126 costs of the HELEN
// test split's fits 0.5% apart on average, 3.5% at most: docs/design-notes.md).
TEST(Landmarker, TheCostFromTheFitsSourceIsNearThePhotosCost) {
  const Fixture& f = fixture();
  FaceDetector detector(f.model.detector);
  const LocateResult r = locate_landmarks(f.model, detector, f.gray);
  ASSERT_TRUE(r.fit);
  ASSERT_FALSE(r.fit->source.region.empty());
  const double from_source = profile_cost(f.model, f.gray, *r.fit);
  const double from_photo = profile_cost(f.model, f.gray, r.fit->judged_shape());
  EXPECT_EQ(r.fit->profile_cost, from_source);
  EXPECT_NEAR(from_source, from_photo, 0.02 * from_photo);
  // A source that lacks the shape's pixels is not used: the photo's cost, to the bit.
  Points away = r.fit->shape.points();
  away.col(0).array() += 0.5 * f.gray.cols;
  const Shape moved(away);
  EXPECT_EQ(profile_cost(f.model, f.gray, moved, r.fit->source),
            profile_cost(f.model, f.gray, moved));
}

TEST(Landmarker, AFaceBoxTurnedTheWrongWayEndsOnTheUprightFace) {
  const Fixture& f = fixture();
  FaceDetector detector(f.model.detector);
  const LocateResult upright = locate_landmarks(f.model, detector, f.gray);
  ASSERT_TRUE(upright.fit);
  // As if the turned pass had found the upright astronaut.
  const LocateResult turned =
      locate_in_box(f.model, f.gray, FaceBox(upright.box.box, 20.0), BoxSource::kDetector);
  ASSERT_TRUE(turned.fit);
  const FitResult turned_only =
      fit(f.model, f.gray,
          initial_shape(f.model, FaceBox(upright.box.box, 20.0), BoxSource::kDetector));
  EXPECT_LE(profile_cost(f.model, f.gray, turned.fit->judged_shape()),
            profile_cost(f.model, f.gray, turned_only.judged_shape()));
  const double eyes = cv::norm(upright.fit->shape.point(36) - upright.fit->shape.point(45));
  EXPECT_LT(mean_point_distance(turned.fit->shape, upright.fit->shape), 0.05 * eyes);
}

// A box on the nose and mouth alone (0.4 of the detector's, centred a fifth of its height below
// its centre) leaves a small fit inside the face; the rescue fits from larger starts bring it to
// the face, and a good box is not changed. On the face, not on the fit from the good box: with
// the shipped model's box convention since the detector looks for faces of 48 px (a larger box
// on the sample, so a larger part box), the rescued fit lies 0.076 eye-corner distances from
// the good fit (0.38 before the rescue); on the validation split's 165 faces from such boxes
// of 0.4 and 0.6, both conventions are rescued alike (models/README.md).
TEST(Landmarker, AStartBoxOnPartOfTheFaceIsRescuedByLargerStarts) {
  const Fixture& f = fixture();
  FaceDetector detector(f.model.detector);
  const LocateResult good = locate_landmarks(f.model, detector, f.gray);
  ASSERT_TRUE(good.fit);
  EXPECT_EQ(good.rescue_scale, 0.0);
  const cv::Rect2d b = good.box.box;
  const double s = 0.4;
  const cv::Rect2d part(b.x + b.width * (1 - s) / 2, b.y + b.height * (1 - s) / 2 + 0.2 * b.height,
                        s * b.width, s * b.height);
  FitOptions off;
  off.rescue_above = 0.0;
  const LocateResult small =
      locate_in_box(f.model, f.gray, FaceBox(part, 0.0), BoxSource::kDetector, off);
  const LocateResult rescued =
      locate_in_box(f.model, f.gray, FaceBox(part, 0.0), BoxSource::kDetector);
  ASSERT_TRUE(small.fit && rescued.fit);
  const double eyes = cv::norm(good.fit->shape.point(36) - good.fit->shape.point(45));
  EXPECT_GT(mean_point_distance(small.fit->shape, good.fit->shape), 0.3 * eyes);
  EXPECT_GT(rescued.rescue_scale, 1.0);
  EXPECT_LT(mean_point_distance(rescued.fit->shape, good.fit->shape), 0.1 * eyes);
  EXPECT_LT(rescued.fit->profile_cost,
            0.9 * profile_cost(f.model, f.gray, small.fit->judged_shape()));
}

// A rescue keeps a fit only with its centre within the start box grown to twice its size, so that
// in a photo of several faces a larger start from one face's box does not end on another's. On
// the sample, from small boxes beside the face, no rescue fit reaches the face even without that
// rule: the test holds the rule's invariant and that the fits stay off the face.
TEST(Landmarker, ARescueStaysAroundItsStartBox) {
  const Fixture& f = fixture();
  FaceDetector detector(f.model.detector);
  const LocateResult good = locate_landmarks(f.model, detector, f.gray);
  ASSERT_TRUE(good.fit);
  const cv::Rect2d b = good.box.box;
  const Eigen::RowVector2d face = good.fit->shape.centroid();
  int tried = 0;
  for (const cv::Point2d offset :
       {cv::Point2d(-0.9, 0), cv::Point2d(0.9, 0), cv::Point2d(0, 0.9)}) {
    const cv::Rect2d beside(b.x + b.width * (0.3 + offset.x), b.y + b.height * (0.3 + offset.y),
                            0.4 * b.width, 0.4 * b.height);
    if ((beside & cv::Rect2d(0, 0, f.gray.cols, f.gray.rows)).area() < beside.area()) continue;
    ++tried;
    const LocateResult r =
        locate_in_box(f.model, f.gray, FaceBox(beside, 0.0), BoxSource::kDetector);
    ASSERT_TRUE(r.fit);
    const cv::Rect2d grown(beside.x - beside.width / 2, beside.y - beside.height / 2,
                           2 * beside.width, 2 * beside.height);
    EXPECT_FALSE(grown.contains(cv::Point2d(face.x(), face.y())));  // the face is not around it
    const Eigen::RowVector2d c = r.fit->shape.centroid();
    if (r.rescue_scale > 0) {
      EXPECT_TRUE(grown.contains(cv::Point2d(c.x(), c.y()))) << offset;
    }
    EXPECT_GT((c - face).norm(), 0.3 * b.width) << offset;  // not moved onto the face
  }
  EXPECT_GE(tried, 2);
}

}  // namespace
