// Box files: a user's detector's boxes, as text lines or an imglab XML.
#include <gtest/gtest.h>

#include <fstream>

#include "mien/core/error.hpp"
#include "mien/shape/box_io.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(BoxFile, LinesGiveEveryBoxOfAnImageInOrderWithItsRoll) {
  const std::string dir = mien::test::temp_dir("boxes_lines");
  write_file(dir + "/boxes.txt",
             "# image x y w h [roll]\n"
             "faces/a.jpg 10 20 100 110\n\n"
             "b.png 1.5 2.5 30 40 -15\n"
             "faces/a.jpg 200 20 50 50\n");
  const auto boxes = read_boxes(dir + "/boxes.txt");
  ASSERT_EQ(boxes.size(), 2u);
  const auto& a = boxes.at(box_key(dir + "/faces/a.jpg"));
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].box, cv::Rect2d(10, 20, 100, 110));
  EXPECT_EQ(a[1].box, cv::Rect2d(200, 20, 50, 50));
  EXPECT_EQ(a[0].roll_deg, 0.0);
  // The key does not depend on how the path is spelled.
  const auto& b = boxes.at(box_key(dir + "/faces/../b.png"));
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].box, cv::Rect2d(1.5, 2.5, 30, 40));
  EXPECT_EQ(b[0].roll_deg, -15.0);
}

TEST(BoxFile, ImglabGivesEveryBoxThatIsNotIgnored) {
  const std::string dir = mien::test::temp_dir("boxes_xml");
  write_file(dir + "/set.xml",
             "<?xml version='1.0'?><dataset><images>"
             "<image file='x.jpg'><box top='5' left='6' width='70' height='80'/>"
             "<box top='1' left='2' width='3' height='4' ignore='1'/>"
             "<box top='100' left='110' width='40' height='40'/></image>"
             "</images></dataset>");
  const auto boxes = read_boxes(dir + "/set.xml");
  const auto& x = boxes.at(box_key(dir + "/x.jpg"));
  ASSERT_EQ(x.size(), 2u);
  EXPECT_EQ(x[0].box, cv::Rect2d(6, 5, 70, 80));
  EXPECT_EQ(x[1].box, cv::Rect2d(110, 100, 40, 40));
}

TEST(BoxFile, MalformedLinesAreRefusedWithTheFileAndLine) {
  const std::string dir = mien::test::temp_dir("boxes_bad");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"a.jpg 1 2 3\n", "expected"},         {"a.jpg 1 2 3 4 5 6\n", "too many"},
      {"a.jpg 1 two 3 4\n", "not a number"}, {"a.jpg 1 2 nan 4\n", "finite"},
      {"a.jpg 1 2 1e300 4\n", "finite"},     {"a.jpg 1 2 0 4\n", "> 0"},
      {"a.jpg 1 2 3 -4\n", "> 0"},           {"a.jpg 1 2 3 4 400\n", "ROLL"},
  };
  for (const auto& [text, why] : bad) {
    write_file(dir + "/b.txt", "# header\n" + text);
    try {
      read_boxes(dir + "/b.txt");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const mien::FormatError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(dir + "/b.txt:2:"), std::string::npos) << m;
      EXPECT_NE(m.find(why), std::string::npos) << m;
    }
  }
  EXPECT_THROW(read_boxes(dir + "/missing.txt"), mien::IoError);
}

}  // namespace
