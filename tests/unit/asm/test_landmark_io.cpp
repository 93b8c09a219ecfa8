#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mien/core/error.hpp"
#include "mien/shape/landmark_io.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {
void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
std::string read(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST(Pts, RoundTripIsOneBasedOnDisk) {
  const std::string dir = mien::test::temp_dir("pts");
  Shape s(3);
  s.set(0, 0.0, 0.0);
  s.set(1, 10.25, 20.5);
  s.set(2, -1.0, 3.0);
  write_pts(dir + "/a.pts", s);
  const std::string text = read(dir + "/a.pts");
  EXPECT_NE(text.find("version: 1\nn_points: 3\n{\n1.000 1.000\n11.250 21.500"), std::string::npos)
      << text;
  const Shape back = read_pts(dir + "/a.pts");
  EXPECT_LT((back.points() - s.points()).norm(), 1e-9);
}

TEST(Pts, ReadsHeaderlessFiles) {
  const std::string dir = mien::test::temp_dir("pts_bare");
  write(dir + "/b.pts", "1 2\n3 4\n\n5.5 6.5\n");
  const Shape s = read_pts(dir + "/b.pts", 3);
  EXPECT_DOUBLE_EQ(s.x(0), 0.0);
  EXPECT_DOUBLE_EQ(s.y(2), 5.5);
}

TEST(Pts, RejectsBadFilesNamingTheFile) {
  const std::string dir = mien::test::temp_dir("pts_bad");
  std::string pts67 = "version: 1\nn_points: 67\n{\n";
  for (int i = 0; i < 67; ++i) pts67 += "1 1\n";
  write(dir + "/67.pts", pts67 + "}\n");
  write(dir + "/nan.pts", "version: 1\nn_points: 2\n{\n1 1\nnan 2\n}\n");
  write(dir + "/count.pts", "version: 1\nn_points: 3\n{\n1 1\n2 2\n}\n");
  write(dir + "/trunc.pts", "version: 1\nn_points: 3\n{\n1 1\n2 2\n");
  write(dir + "/junk.pts", "hello world\n");
  write(dir + "/huge.pts", "version: 1\nn_points: 1\n{\n1e12 5\n}\n");  // overflowed int casts
  for (const std::string name : {"67", "nan", "count", "trunc", "junk", "huge"}) {
    const std::string path = dir + "/" + name + ".pts";
    try {
      read_pts(path, 68);
      ADD_FAILURE() << name << " was accepted";
    } catch (const mien::FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(read_pts(dir + "/missing.pts"), mien::IoError);
}

// A part index sizes the shape: 2147483647 overflowed, 1e9 asked for gigabytes (fuzzing finds).
TEST(Imglab, HugePartIndicesAreFormatErrors) {
  const std::string dir = mien::test::temp_dir("imglab_huge");
  for (const char* index : {"2147483647", "1000000000", "99999999999"}) {
    const std::string path = dir + "/h.xml";
    write(path, std::string("<dataset><images><image file='a.jpg'><box top='1' left='1' "
                            "width='5' height='5'><part name='") +
                    index + "' x='1' y='2'/></box></image></images></dataset>\n");
    try {
      read_imglab(path);
      ADD_FAILURE() << index << " was accepted";
    } catch (const mien::FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST(Imglab, RoundTripBoxesAndParts) {
  const std::string dir = mien::test::temp_dir("imglab");
  ImglabImage im;
  im.file = "face.jpg";
  ImglabBox box;
  box.box = {10, 20, 30, 40};
  box.parts = mien::test::ellipse(5, 25, 40, 10, 12);
  for (int i = 0; i < 5; ++i)
    box.parts.set(i, std::round(box.parts.x(i)), std::round(box.parts.y(i)));
  im.boxes.push_back(box);
  write_imglab(dir + "/set.xml", {im});
  const auto back = read_imglab(dir + "/set.xml");
  ASSERT_EQ(back.size(), 1u);
  ASSERT_EQ(back[0].boxes.size(), 1u);
  EXPECT_EQ(back[0].file, "face.jpg");
  EXPECT_DOUBLE_EQ(back[0].boxes[0].box.width, 30);
  EXPECT_LT((back[0].boxes[0].parts.points() - box.parts.points()).norm(), 1e-9);
  // As a dataset, the parts come inline and the image path is resolved against the XML's folder.
  const auto entries = read_dataset(dir + "/set.xml");
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].image, dir + "/face.jpg");
  ASSERT_TRUE(entries[0].shape.has_value());
  write(dir + "/broken.xml", "<dataset><images><image file='x.jpg'><box top='1'>");
  EXPECT_THROW(read_imglab(dir + "/broken.xml"), mien::FormatError);
}

TEST(Imglab, EveryAnnotatedFaceIsAnEntryNamedByItsIndex) {
  const std::string dir = mien::test::temp_dir("imglab_faces");
  ImglabBox a, b, ignored, bare;
  a.box = {10, 20, 30, 40};
  a.parts = mien::test::ellipse(5, 25, 40, 10, 12);
  b.box = {100, 20, 30, 40};
  b.parts = mien::test::ellipse(5, 115, 40, 10, 12);
  ignored = b;
  ignored.ignore = true;
  bare.box = {200, 20, 30, 40};  // a box without parts is no face to learn from
  // A file name that needs escaping in XML survives the round trip.
  const std::vector<ImglabImage> images = {
      {"group & co's.jpg", {a, ignored, bare, b}}, {"one.jpg", {b}}, {"none.jpg", {bare}}};
  write_imglab(dir + "/set.xml", images);
  const auto entries = read_dataset(dir + "/set.xml");
  ASSERT_EQ(entries.size(), 4u);
  EXPECT_EQ(entries[0].image, dir + "/group & co's.jpg");
  EXPECT_EQ(entry_name(entries[0]), "group & co's_0");
  EXPECT_EQ(entry_name(entries[1]), "group & co's_1");
  ASSERT_TRUE(entries[0].shape && entries[1].shape);
  EXPECT_NEAR(entries[0].shape->x(0), std::round(a.parts.x(0)), 1e-9);
  EXPECT_NEAR(entries[1].shape->x(0), std::round(b.parts.x(0)), 1e-9);
  EXPECT_EQ(entry_name(entries[2]), "one");  // one face: the image's own stem
  EXPECT_TRUE(entries[2].shape.has_value());
  EXPECT_EQ(entry_name(entries[3]), "none");  // no face: an entry without landmarks
  EXPECT_FALSE(entries[3].shape.has_value());
}

TEST(ListFile, ResolvesRelativePathsAndSkipsComments) {
  const std::string dir = mien::test::temp_dir("list");
  write(dir + "/l.txt", "# a comment\nimg/a.jpg\n\n/abs/b.png marks/b.pts\n");
  const auto e = read_list(dir + "/l.txt");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].image, dir + "/img/a.jpg");
  EXPECT_TRUE(e[0].landmarks.empty());
  EXPECT_EQ(e[1].image, "/abs/b.png");
  EXPECT_EQ(e[1].landmarks, dir + "/marks/b.pts");
  write(dir + "/bad.txt", "a.jpg b.pts extra\n");
  EXPECT_THROW(read_list(dir + "/bad.txt"), mien::FormatError);
}

TEST(ImageDir, PairsImagesWithSameStemPts) {
  const std::string dir = mien::test::temp_dir("scan");
  write(dir + "/b.jpg", "x");
  write(dir + "/a.png", "x");
  write(dir + "/a.pts", "1 1\n");
  write(dir + "/notes.txt", "x");
  const auto e = scan_image_dir(dir);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(std::filesystem::path(e[0].image).filename(), "a.png");
  EXPECT_EQ(e[0].landmarks, dir + "/a.pts");
  EXPECT_TRUE(e[1].landmarks.empty());
}
