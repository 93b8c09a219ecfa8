// Real files in the standard formats: dlib's imglab XML and menpo's .pts.
#include <gtest/gtest.h>

#include "mien/shape/landmark_io.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

TEST(RealFormats, DlibImglabExamples) {
  const std::string root = mien::test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset: real-data test skipped";
  const auto images =
      read_imglab(root + "/formats/dlib_examples_faces/training_with_face_landmarks.xml");
  ASSERT_FALSE(images.empty());
  EXPECT_EQ(images[0].file, "2007_007763.jpg");
  ASSERT_FALSE(images[0].boxes.empty());
  EXPECT_DOUBLE_EQ(images[0].boxes[0].box.y, 90);
  EXPECT_DOUBLE_EQ(images[0].boxes[0].box.x, 194);
  ASSERT_EQ(images[0].boxes[0].parts.size(), 68);
  EXPECT_DOUBLE_EQ(images[0].boxes[0].parts.x(0), 201);
  EXPECT_DOUBLE_EQ(images[0].boxes[0].parts.y(0), 107);
}

TEST(RealFormats, MenpoPtsSamples) {
  const std::string root = mien::test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset: real-data test skipped";
  for (const std::string name : {"einstein", "takeo"}) {
    const Shape s = read_pts(root + "/formats/menpo_pts_samples/" + name + ".pts", 68);
    EXPECT_TRUE(s.all_finite());
    EXPECT_GT(s.rms_radius(), 10.0);
  }
}
