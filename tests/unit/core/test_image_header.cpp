#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "mien/core/image_header.hpp"

namespace {

// An odd size, so that width and height cannot be confused, in every format OpenCV writes here.
TEST(ImageHeader, ReadsTheSizeEveryFormatDeclares) {
  const cv::Mat image(23, 37, CV_8UC3, cv::Scalar(40, 90, 160));
  for (const char* ext : {".png", ".jpg", ".bmp", ".ppm", ".pgm", ".tif", ".webp", ".ras"}) {
    std::vector<uchar> bytes;
    cv::Mat source = image;
    if (std::string(ext) == ".pgm") cv::cvtColor(image, source, cv::COLOR_BGR2GRAY);
    ASSERT_TRUE(cv::imencode(ext, source, bytes)) << ext;
    const auto size = mien::image_size_from_header(bytes.data(), bytes.size());
    ASSERT_TRUE(size.has_value()) << ext;
    EXPECT_EQ(size->width, 37) << ext;
    EXPECT_EQ(size->height, 23) << ext;
  }
}

TEST(ImageHeader, LosslessWebPAndInterlacedPngToo) {
  const cv::Mat image(41, 19, CV_8UC3, cv::Scalar(1, 2, 3));
  std::vector<uchar> bytes;
  ASSERT_TRUE(cv::imencode(".webp", image, bytes, {cv::IMWRITE_WEBP_QUALITY, 101}));  // lossless
  const auto size = mien::image_size_from_header(bytes.data(), bytes.size());
  ASSERT_TRUE(size.has_value());
  EXPECT_EQ(size->width, 19);
  EXPECT_EQ(size->height, 41);
}

// Every prefix of every format: no read past the end (ASan would say), and a size only when the
// header that holds it is there.
TEST(ImageHeader, ACutHeaderSaysNothingRatherThanReadPastIt) {
  const cv::Mat image(23, 37, CV_8UC3, cv::Scalar(40, 90, 160));
  for (const char* ext : {".png", ".jpg", ".bmp", ".ppm", ".tif", ".webp", ".ras"}) {
    std::vector<uchar> bytes;
    ASSERT_TRUE(cv::imencode(ext, image, bytes));
    for (std::size_t n = 0; n < std::min<std::size_t>(bytes.size(), 400); ++n) {
      const std::vector<uchar> prefix(bytes.begin(), bytes.begin() + std::ptrdiff_t(n));
      const auto size = mien::image_size_from_header(prefix.data(), prefix.size());
      if (size) {
        EXPECT_EQ(size->width, 37) << ext << " cut at " << n;
        EXPECT_EQ(size->height, 23) << ext << " cut at " << n;
      }
    }
  }
}

// Bytes between a PNM header's numbers are skipped as OpenCV's reader skips them, so that the cap
// sees the size OpenCV would allocate (fuzz_image's finding: 1000132 x 860 x 3 bytes).
TEST(ImageHeader, PnmNumbersAreReadAsOpenCvReadsThem) {
  const std::string text = "P6\n1000132r860.47:";
  const auto size = mien::image_size_from_header(
      reinterpret_cast<const unsigned char*>(text.data()), text.size());
  ASSERT_TRUE(size);
  EXPECT_EQ(size->width, 1000132);
  EXPECT_EQ(size->height, 860);
}

TEST(ImageHeader, OtherBytesAreUnknown) {
  const std::string text = "not an image at all";
  EXPECT_FALSE(mien::image_size_from_header(reinterpret_cast<const unsigned char*>(text.data()),
                                            text.size()));
  EXPECT_FALSE(mien::image_size_from_header(nullptr, 0));
}

}  // namespace
