#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "mien/core/error.hpp"
#include "mien/core/image_io.hpp"
#include "synthetic.hpp"

namespace {

TEST(ImageIo, ReadsWhatOpenCvWrote) {
  const std::string dir = mien::test::temp_dir("image_io");
  cv::Mat m(20, 30, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::imwrite(dir + "/a.png", m);
  const cv::Mat back = mien::read_image(dir + "/a.png", cv::IMREAD_COLOR);
  ASSERT_EQ(back.size(), m.size());
  EXPECT_EQ(cv::norm(back, m, cv::NORM_INF), 0.0);
  EXPECT_EQ(mien::read_image(dir + "/a.png", cv::IMREAD_GRAYSCALE).channels(), 1);
}

TEST(ImageIo, SaysWhatIsWrongWithTheFile) {
  const std::string dir = mien::test::temp_dir("image_io_bad");
  EXPECT_THROW(mien::read_image(dir + "/missing.png", cv::IMREAD_COLOR), mien::IoError);
  EXPECT_THROW(mien::read_image(dir, cv::IMREAD_COLOR), mien::IoError);
  std::ofstream(dir + "/empty.png");
  EXPECT_THROW(mien::read_image(dir + "/empty.png", cv::IMREAD_COLOR), mien::FormatError);
  std::ofstream(dir + "/text.png") << "not an image";
  EXPECT_THROW(mien::read_image(dir + "/text.png", cv::IMREAD_COLOR), mien::FormatError);
  // A JPEG cut before its end-of-image marker.
  std::vector<uchar> jpeg;
  cv::imencode(".jpg", cv::Mat(32, 32, CV_8UC3, cv::Scalar(90, 90, 90)), jpeg);
  std::ofstream(dir + "/cut.jpg", std::ios::binary)
      .write(reinterpret_cast<const char*>(jpeg.data()), std::streamsize(jpeg.size() / 2));
  try {
    mien::read_image(dir + "/cut.jpg", cv::IMREAD_COLOR);
    FAIL() << "no throw";
  } catch (const mien::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated JPEG"), std::string::npos);
  }
}

}  // namespace
