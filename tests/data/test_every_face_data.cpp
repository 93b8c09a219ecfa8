// Every face of a photo (locate_every_face, mien-asm-fit --all-faces) on dlib's example photos:
// PASCAL VOC photos of groups with their faces annotated, a collage of faces and one of dogs.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "mien/core/image_io.hpp"
#include "mien/shape/landmark_io.hpp"
#include "mien/shape/landmarker.hpp"
#include "shipped.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

struct Tally {
  int annotated = 0;    // fits whose centre lies in an annotated face's box (each box once)
  int false_faces = 0;  // fits in annotated photos that lie in no annotated box, or a second time
  int dogs = 0;         // fits in the photo of dogs
  std::vector<Shape> shapes;  // every fit, photo by photo
};

Tally every_face(const std::string& folder,
                 const std::map<std::string, std::vector<cv::Rect2d>>& truth,
                 const LocateOptions& options) {
  const AsmModel& model = mien::test::shipped_model();
  FaceDetector detector(model.detector);
  Tally t;
  for (const std::string name :
       {"2007_007763", "2008_001009", "2008_001322", "2008_002079", "2008_002470", "2008_002506",
        "2008_004176", "2008_007676", "2009_004587", "dogs"}) {
    cv::Mat gray;
    cv::cvtColor(mien::read_image(folder + "/" + name + ".jpg", cv::IMREAD_COLOR), gray,
                 cv::COLOR_BGR2GRAY);
    std::vector<bool> used(truth.count(name) ? truth.at(name).size() : 0, false);
    for (const LocateResult& r : locate_every_face(model, detector, gray, options)) {
      t.shapes.push_back(r.fit->shape);
      if (name == "dogs") {
        ++t.dogs;
        continue;
      }
      const cv::Point2d c(r.fit->shape.centroid()(0), r.fit->shape.centroid()(1));
      bool found = false;
      for (size_t k = 0; k < used.size() && !found; ++k) {
        if (!used[k] && truth.at(name)[k].contains(c)) used[k] = found = true;
      }
      ++(found ? t.annotated : t.false_faces);
    }
  }
  return t;
}

}  // namespace

// The shipped model's detector (scale steps of 1.15, one window a face) finds false boxes on
// clutter and on the dogs; their fits look like no face (profile cost above reject_above) and
// are dropped, while every face found in the annotated photos is kept. The figures measured
// (2026-12-22, seventh session): 12 of the 43 annotated faces kept, none false, no dog; without
// the rejection the same 12 and 5 false faces and one dog. (Most annotated faces are below the
// smallest size searched: faces of an eighth of the photo's longer side.)
TEST(EveryFace, FalseBoxesAreDroppedAndTheFacesKept) {
  const std::string root = mien::test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset: real-data test skipped";
  const std::string folder = root + "/formats/dlib_examples_faces";
  std::map<std::string, std::vector<cv::Rect2d>> truth;
  int annotated = 0;
  for (const std::string xml : {"training.xml", "testing.xml"}) {
    for (const ImglabImage& image : read_imglab(folder + "/" + xml)) {
      const std::string stem = image.file.substr(0, image.file.rfind('.'));
      for (const ImglabBox& b : image.boxes) truth[stem].push_back(b.box), ++annotated;
    }
  }
  ASSERT_EQ(annotated, 43);
  LocateOptions keep_all;
  keep_all.reject_above = 0.0;
  const Tally with = every_face(folder, truth, {}), without = every_face(folder, truth, keep_all);
  std::cout << "dlib's example photos, every face: " << with.annotated << " of " << annotated
            << " annotated faces, " << with.false_faces << " false, " << with.dogs
            << " on the dogs; without the rejection " << without.annotated << ", "
            << without.false_faces << ", " << without.dogs << "\n";
  EXPECT_EQ(with.annotated, without.annotated);  // no true face dropped
  EXPECT_GE(with.annotated, 10);
  EXPECT_EQ(with.false_faces, 0);
  EXPECT_EQ(with.dogs, 0);
  EXPECT_GE(without.false_faces + without.dogs, 3);  // the rejection has work to do
}

// The cascade runs on OpenCV's threads, which hand its windows over in no fixed order: the faces
// and their order must not depend on it (two faces of one size in 2008_002506 came out in either
// order before the boxes were ordered by position too).
TEST(EveryFace, OneThreadGivesWhatManyGive) {
  const std::string root = mien::test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset: real-data test skipped";
  const std::string folder = root + "/formats/dlib_examples_faces";
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const Tally one = every_face(folder, {}, {});
  cv::setNumThreads(std::max(threads, 2));
  for (int run = 0; run < 3; ++run) {
    const Tally many = every_face(folder, {}, {});
    ASSERT_EQ(many.shapes.size(), one.shapes.size());
    for (size_t k = 0; k < one.shapes.size(); ++k)
      EXPECT_EQ(mean_point_distance(many.shapes[k], one.shapes[k]), 0.0) << "face " << k;
  }
  cv::setNumThreads(threads);
}
