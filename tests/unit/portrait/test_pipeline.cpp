// The pipeline as mien-portrait runs it, with the shipped models on the shipped sample face.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "mien/core/error.hpp"
#include "mien/fap/fap_table_io.hpp"
#include "mien/portrait/pipeline.hpp"
#include "shipped.hpp"

using namespace mien::portrait;

namespace {

struct Fixture {
  const mien::shape::AsmModel& model = mien::test::shipped_model();
  const mien::fap::FapTable& table = mien::test::shipped_table();
  cv::Mat photo = mien::test::sample_photo("astronaut.png", cv::IMREAD_COLOR);
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

TEST(Pipeline, NeutralThenEveryExpressionWithItsPhotoShapeAndPortrait) {
  const Fixture& f = fixture();
  Pipeline pipeline(f.table, &f.model, PipelineOptions{});
  const PipelineResult r = pipeline.run(f.photo);
  const std::vector<std::string> names = {"neutral", "happy", "sad", "surprised"};
  ASSERT_EQ(r.frames.size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(r.frames[i].name, names[i]);
    EXPECT_EQ(r.frames[i].photo.size(), f.photo.size());
    EXPECT_EQ(r.frames[i].portrait.size(), f.photo.size());
    EXPECT_EQ(r.frames[i].shape.size(), 68);
  }
  EXPECT_NE(r.landmarks.find("fitted"), std::string::npos);
  EXPECT_TRUE(r.solver_failures.empty());
  // The expression moved the landmarks.
  EXPECT_GT(mien::shape::mean_point_distance(r.frames[1].shape, r.frames[0].shape), 0.1);
}

TEST(Pipeline, GivenLandmarksSkipTheModelAndThreadsDoNotChangeTheResult) {
  const Fixture& f = fixture();
  Pipeline fitter(f.table, &f.model, PipelineOptions{});
  const mien::shape::Shape neutral = fitter.run(f.photo).frames[0].shape;
  PipelineOptions one;
  one.expressions = {"happy"};
  PipelineOptions two = one;
  two.threads = 2;
  Pipeline a(f.table, nullptr, one), b(f.table, nullptr, two);
  const PipelineResult ra = a.run(f.photo, neutral), rb = b.run(f.photo, neutral);
  ASSERT_EQ(ra.frames.size(), 2u);
  EXPECT_TRUE(ra.landmarks.empty());
  for (size_t i = 0; i < ra.frames.size(); ++i)
    EXPECT_EQ(cv::norm(ra.frames[i].portrait, rb.frames[i].portrait, cv::NORM_INF), 0.0);
  EXPECT_THROW(a.run(f.photo), StageError);  // no landmarks and no model
  mien::shape::Shape outside = neutral;
  for (int i = 0; i < outside.size(); ++i) outside.set(i, neutral.x(i) + 5000, neutral.y(i));
  try {
    a.run(f.photo, outside);
    ADD_FAILURE() << "landmarks off the photo were taken";
  } catch (const StageError& e) {
    EXPECT_EQ(e.stage(), "landmarks");
  }
}

// The astronaut's landmarks with her eyes closed (each lid's points on the lower lid's): the
// expressions are made with the mean face's IRISDO, and the result says so.
TEST(Pipeline, ClosedEyesAreMadeWithTheMeanFacesIrisUnitAndSaySo) {
  const Fixture& f = fixture();
  Pipeline fitter(f.table, &f.model, PipelineOptions{});
  mien::shape::Shape closed = fitter.run(f.photo).frames[0].shape;
  EXPECT_TRUE(fitter.run(f.photo).mean_face_units.empty());
  for (auto [upper, lower] : {std::pair{37, 41}, {38, 40}, {43, 47}, {44, 46}}) {
    closed.set(upper, closed.x(upper), closed.y(lower));
  }
  PipelineOptions o;
  o.expressions = {"surprised"};
  o.stylize = false;
  Pipeline pipeline(f.table, nullptr, o);
  const PipelineResult r = pipeline.run(f.photo, closed);
  ASSERT_EQ(r.frames.size(), 2u);
  EXPECT_EQ(r.mean_face_units, std::vector<std::string>{"IRISDO"});
  bool said = false;
  for (const auto& w : r.warnings) said = said || w.find("IRISDO") != std::string::npos;
  EXPECT_TRUE(said);
}

// The method takes a neutral face: the astronaut, who smiles with her teeth, is told that her
// expressions are added to her smile; the London sample's closed mouth is not.
TEST(Pipeline, AFaceThatShowsItsTeethIsToldItIsNotNeutral) {
  const Fixture& f = fixture();
  PipelineOptions o;
  o.stylize = false;
  Pipeline pipeline(f.table, &f.model, o);
  auto said = [](const PipelineResult& r) {
    for (const auto& w : r.warnings)
      if (w.find("not a neutral face") != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(said(pipeline.run(f.photo)));
  const cv::Mat london = mien::test::sample_photo("london_010_neutral.jpg", cv::IMREAD_COLOR);
  EXPECT_FALSE(said(pipeline.run(london)));
}

TEST(Pipeline, RefusesWhatItCannotMake) {
  const Fixture& f = fixture();
  PipelineOptions o;
  o.expressions = {"angry"};
  EXPECT_THROW(Pipeline(f.table, &f.model, o), mien::InvalidArgument);
  o.expressions = {"neutral"};
  EXPECT_THROW(Pipeline(f.table, &f.model, o), mien::InvalidArgument);
  o.expressions = {"happy"};
  o.mu = {9.0, 9.0};
  EXPECT_THROW(Pipeline(f.table, &f.model, o), mien::InvalidArgument);
  PipelineOptions plain;
  plain.stylize = false;
  plain.expressions = {"sad"};
  Pipeline p(f.table, &f.model, plain);
  const PipelineResult r = p.run(f.photo);
  EXPECT_TRUE(r.frames[1].portrait.empty());
}

TEST(Pipeline, FaceCropIsASquareInsideTheImage) {
  mien::shape::Shape s(2);
  s.set(0, 200, 200);
  s.set(1, 300, 250);  // a 100 x 50 box: a square of 180 around its centre (250, 225)
  EXPECT_EQ(face_crop(s, cv::Size(500, 500)), cv::Rect(160, 135, 180, 180));
  EXPECT_EQ(face_crop(s, cv::Size(300, 300)), cv::Rect(160, 135, 140, 165));
}

}  // namespace
