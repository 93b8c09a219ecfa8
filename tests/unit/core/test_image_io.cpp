#include <gtest/gtest.h>
#include <zlib.h>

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

namespace {

std::string write_bytes(const std::string& path, const std::vector<uchar>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return path;
}

std::string message_of(const std::string& path, std::int64_t max_pixels) {
  try {
    mien::read_image(path, cv::IMREAD_COLOR, max_pixels);
  } catch (const mien::FormatError& e) {
    return e.what();
  }
  return "";
}

// The cap holds from the header, before decoding: a PNG that declares 20000 x 20000 in about a
// kilobyte is refused without the 1.2 GB it would decode to.
TEST(ImageIo, RefusesMorePixelsThanTheCapBeforeDecoding) {
  const std::string dir = mien::test::temp_dir("image_io_cap");
  std::vector<uchar> png;
  cv::imencode(".png", cv::Mat(30, 40, CV_8UC3, cv::Scalar(5, 6, 7)), png);
  const std::string path = write_bytes(dir + "/a.png", png);
  EXPECT_EQ(mien::read_image(path, cv::IMREAD_COLOR, 1200).cols, 40);
  EXPECT_NE(message_of(path, 1199).find("40x30 pixels is more than the cap of 1199"),
            std::string::npos);
  // The same file with its IHDR saying 20000 x 20000 (and its checksum mended).
  std::vector<uchar> huge = png;
  for (int i = 0; i < 2; ++i) {
    huge[16 + 4 * i + 2] = 0x4E;  // 20000 = 0x00004E20
    huge[16 + 4 * i + 3] = 0x20;
  }
  const uLong crc = crc32(crc32(0, nullptr, 0), huge.data() + 12, 17);
  for (int i = 0; i < 4; ++i) huge[29 + i] = uchar(crc >> (24 - 8 * i));
  const std::string big = write_bytes(dir + "/huge.png", huge);
  EXPECT_NE(message_of(big, mien::kDefaultMaxImagePixels).find("20000x20000 pixels"),
            std::string::npos);
  EXPECT_THROW(mien::read_image(path, cv::IMREAD_COLOR, 0), mien::InvalidArgument);
}

TEST(ImageIo, TheDefaultCapIsSettable) {
  EXPECT_EQ(mien::default_max_image_pixels(), mien::kDefaultMaxImagePixels);
  mien::set_default_max_image_pixels(77);
  EXPECT_EQ(mien::default_max_image_pixels(), 77);
  mien::set_default_max_image_pixels(mien::kDefaultMaxImagePixels);
  EXPECT_THROW(mien::set_default_max_image_pixels(0), mien::InvalidArgument);
}

// A cut or damaged PNG is named by the project's message alone (libpng would print its own).
TEST(ImageIo, ACorruptPngIsNamedBeforeLibpngSeesIt) {
  const std::string dir = mien::test::temp_dir("image_io_png");
  cv::Mat noise(64, 64, CV_8UC3);
  cv::randu(noise, 0, 255);
  std::vector<uchar> png;
  cv::imencode(".png", noise, png);
  const std::vector<uchar> cut(png.begin(), png.begin() + std::ptrdiff_t(png.size() / 2));
  EXPECT_NE(message_of(write_bytes(dir + "/cut.png", cut), 1 << 20).find("corrupt PNG: truncated"),
            std::string::npos);
  std::vector<uchar> flipped = png;
  flipped[png.size() / 2] ^= 0xFF;
  EXPECT_NE(message_of(write_bytes(dir + "/flip.png", flipped), 1 << 20).find("checksum error"),
            std::string::npos);
  // 16-bit grey, stored and compressed, is whole and read.
  for (const auto& flags : std::vector<std::vector<int>>{{cv::IMWRITE_PNG_COMPRESSION, 0}, {}}) {
    std::vector<uchar> grey16;
    cv::imencode(".png", cv::Mat(17, 13, CV_16UC1, cv::Scalar(40000)), grey16, flags);
    EXPECT_EQ(mien::read_image(write_bytes(dir + "/g16.png", grey16), cv::IMREAD_GRAYSCALE).cols,
              13);
  }
}

// A PNG made by hand: 3 x 2 grey pixels, 8 bits, Adam7-interlaced, with `data_bytes` of its
// filtered image data (10 make it whole: passes 1, 4 and 6 hold one pixel each, pass 7 a row of
// three, each row behind a filter byte).
std::vector<uchar> interlaced_png(int data_bytes) {
  std::vector<uchar> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  auto chunk = [&](const char* type, const std::vector<uchar>& body) {
    const auto n = uint32_t(body.size());
    for (int i = 3; i >= 0; --i) out.push_back(uchar(n >> (8 * i)));
    std::vector<uchar> typed(type, type + 4);
    typed.insert(typed.end(), body.begin(), body.end());
    out.insert(out.end(), typed.begin(), typed.end());
    const uLong crc = crc32(crc32(0, nullptr, 0), typed.data(), uInt(typed.size()));
    for (int i = 3; i >= 0; --i) out.push_back(uchar(crc >> (8 * i)));
  };
  chunk("IHDR", {0, 0, 0, 3, 0, 0, 0, 2, 8, 0, 0, 0, 1});
  const std::vector<uchar> rows = {0, 10, 0, 30, 0, 20, 0, 40, 50, 60};
  std::vector<uchar> packed(64);
  uLongf packed_size = packed.size();
  compress(packed.data(), &packed_size, rows.data(), uLong(data_bytes));
  packed.resize(packed_size);
  chunk("IDAT", packed);
  chunk("IEND", {});
  return out;
}

TEST(ImageIo, InterlacedPngDataIsCountedPassByPass) {
  const std::string dir = mien::test::temp_dir("image_io_adam7");
  const cv::Mat whole =
      mien::read_image(write_bytes(dir + "/whole.png", interlaced_png(10)), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(whole.size(), cv::Size(3, 2));
  EXPECT_EQ(whole.at<uchar>(0, 0), 10);  // pass 1
  EXPECT_EQ(whole.at<uchar>(0, 2), 30);  // pass 4
  EXPECT_EQ(whole.at<uchar>(0, 1), 20);  // pass 6
  EXPECT_EQ(whole.at<uchar>(1, 2), 60);  // pass 7
  EXPECT_NE(message_of(write_bytes(dir + "/short.png", interlaced_png(9)), 100)
                .find("truncated image data (9 of 10 bytes)"),
            std::string::npos);
}

}  // namespace
