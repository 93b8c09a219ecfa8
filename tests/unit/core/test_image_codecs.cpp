// libcore's own PNG and JPEG codecs against OpenCV's: the same pixels for the same bytes and flags.
#include <gtest/gtest.h>
#include <png.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mien/core/error.hpp"
#include "mien/core/image_codecs.hpp"
#include "mien/core/memory_policy.hpp"

namespace {

const int kFlags[] = {cv::IMREAD_COLOR, cv::IMREAD_GRAYSCALE, cv::IMREAD_UNCHANGED};

cv::Mat noise(int rows, int cols, int type, unsigned seed) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, CV_MAT_DEPTH(type) == CV_16U ? 65536 : 256);
  return m;
}

// Equal size, type and every value (a message saying which when not).
void expect_same(const cv::Mat& ours, const cv::Mat& opencv, const std::string& what) {
  ASSERT_FALSE(opencv.empty()) << what;
  ASSERT_FALSE(ours.empty()) << what;
  ASSERT_EQ(ours.size(), opencv.size()) << what;
  ASSERT_EQ(ours.type(), opencv.type()) << what;
  EXPECT_EQ(cv::norm(ours, opencv, cv::NORM_INF), 0.0) << what;
}

void expect_as_opencv(const std::vector<uchar>& bytes, const std::string& what) {
  for (const int flags : kFlags) {
    std::string why;
    const cv::Mat ours = mien::decode_image(bytes.data(), bytes.size(), flags, &why);
    EXPECT_TRUE(why.empty()) << what << ": " << why;
    expect_same(ours, cv::imdecode(bytes, flags), what + ", flags " + std::to_string(flags));
  }
}

// A PNG written by libpng with a layout OpenCV's encoder never writes (palette, grey with alpha,
// 2-bit grey, a transparent colour key, interlacing).
struct PngLayout {
  const char* name;
  int colour_type, bit_depth;
  bool interlaced, transparent_key;
};

std::vector<uchar> png_with(const PngLayout& l, int width, int height) {
  std::vector<uchar> out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, size_t n) {
        auto* v = static_cast<std::vector<uchar>*>(png_get_io_ptr(p));
        v->insert(v->end(), data, data + n);
      },
      nullptr);
  png_set_IHDR(png, info, width, height, l.bit_depth, l.colour_type,
               l.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  std::vector<png_color> palette(16);
  std::vector<png_byte> alpha(16);
  for (int k = 0; k < 16; ++k) {
    palette[k] = {png_byte(16 * k), png_byte(255 - 16 * k), png_byte(7 * k)};
    alpha[k] = png_byte(255 - 10 * k);
  }
  if (l.colour_type == PNG_COLOR_TYPE_PALETTE) {
    png_set_PLTE(png, info, palette.data(), 16);
    if (l.transparent_key) png_set_tRNS(png, info, alpha.data(), 16, nullptr);
  } else if (l.transparent_key) {
    png_color_16 key{};
    key.red = key.green = key.blue = key.gray = 3;
    png_set_tRNS(png, info, nullptr, 0, &key);
  }
  png_write_info(png, info);
  const int channels = png_get_channels(png, info);
  const size_t row_bytes = (size_t(width) * channels * l.bit_depth + 7) / 8;
  const int top = l.colour_type == PNG_COLOR_TYPE_PALETTE ? 16 : 1 << std::min(l.bit_depth, 8);
  cv::RNG rng(7);
  std::vector<std::vector<png_byte>> rows(height, std::vector<png_byte>(row_bytes));
  for (auto& row : rows) {
    if (l.bit_depth < 8 || l.colour_type == PNG_COLOR_TYPE_PALETTE) {
      // Packed or indexed samples: values below `top` in every field.
      const int per_byte = 8 / l.bit_depth;
      for (size_t i = 0; i < row_bytes; ++i) {
        int byte = 0;
        for (int k = 0; k < per_byte; ++k) byte = (byte << l.bit_depth) | rng.uniform(0, top);
        row[i] = png_byte(byte);
      }
    } else {
      for (auto& b : row) b = png_byte(rng.uniform(0, 256));
    }
  }
  std::vector<png_bytep> pointers;
  for (auto& row : rows) pointers.push_back(row.data());
  png_write_image(png, pointers.data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return out;
}

TEST(ImageCodecs, PngAsOpenCvReadsIt) {
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
    std::vector<uchar> bytes;
    ASSERT_TRUE(cv::imencode(".png", noise(23, 31, type, unsigned(type)), bytes));
    expect_as_opencv(bytes, "OpenCV's PNG of type " + std::to_string(type));
  }
  std::vector<uchar> bilevel;
  ASSERT_TRUE(
      cv::imencode(".png", noise(17, 19, CV_8UC1, 3) > 128, bilevel, {cv::IMWRITE_PNG_BILEVEL, 1}));
  expect_as_opencv(bilevel, "a 1-bit PNG");
  const PngLayout layouts[] = {
      {"palette", PNG_COLOR_TYPE_PALETTE, 8, false, false},
      {"palette with alpha", PNG_COLOR_TYPE_PALETTE, 4, false, true},
      {"grey with alpha", PNG_COLOR_TYPE_GRAY_ALPHA, 8, false, false},
      {"2-bit grey", PNG_COLOR_TYPE_GRAY, 2, false, false},
      {"colour key", PNG_COLOR_TYPE_RGB, 8, false, true},
      {"grey key", PNG_COLOR_TYPE_GRAY, 8, false, true},
      {"interlaced colour", PNG_COLOR_TYPE_RGB, 8, true, false},
      {"interlaced 16-bit grey", PNG_COLOR_TYPE_GRAY, 16, true, false},
  };
  for (const PngLayout& l : layouts) expect_as_opencv(png_with(l, 29, 13), l.name);
}

TEST(ImageCodecs, JpegAsOpenCvReadsIt) {
  const cv::Mat colour = noise(37, 45, CV_8UC3, 5);
  cv::Mat smooth;
  cv::resize(colour, smooth, {90, 74});  // a smoother picture than noise, as photos are
  for (const cv::Mat& m : {colour, smooth, cv::Mat(noise(40, 24, CV_8UC1, 6))}) {
    for (const bool progressive : {false, true}) {
      std::vector<uchar> bytes;
      ASSERT_TRUE(cv::imencode(".jpg", m, bytes, {cv::IMWRITE_JPEG_PROGRESSIVE, progressive}));
      expect_as_opencv(bytes, "a JPEG of " + std::to_string(m.channels()) + " channels" +
                                  (progressive ? ", progressive" : ""));
    }
  }
}

// A JPEG with an EXIF block (APP1) stating `orientation`, inserted after the start-of-image.
std::vector<uchar> with_orientation(std::vector<uchar> jpeg, int orientation, bool motorola) {
  std::vector<uchar> tiff = motorola ? std::vector<uchar>{'M', 'M', 0, 42, 0, 0, 0, 8}
                                     : std::vector<uchar>{'I', 'I', 42, 0, 8, 0, 0, 0};
  auto u16 = [&](int v) {
    if (motorola) {
      tiff.push_back(uchar(v >> 8)), tiff.push_back(uchar(v));
    } else {
      tiff.push_back(uchar(v)), tiff.push_back(uchar(v >> 8));
    }
  };
  auto u32 = [&](int v) {
    motorola ? (u16(v >> 16), u16(v & 0xFFFF)) : (u16(v & 0xFFFF), u16(v >> 16));
  };
  u16(2);       // two entries: an unrelated tag first, then the orientation
  u16(0x010F);  // Make, ASCII, 4 bytes in place
  u16(2);
  u32(4);
  for (const uchar c : {uchar('m'), uchar('i'), uchar('e'), uchar(0)}) tiff.push_back(c);
  u16(0x0112);  // Orientation, SHORT, count 1, the value in the field's first two bytes
  u16(3);
  u32(1);
  u16(orientation), u16(0);
  for (int k = 0; k < 4; ++k) tiff.push_back(0);  // no next directory
  std::vector<uchar> app1 = {0xFF, 0xE1, 0, 0, 'E', 'x', 'i', 'f', 0, 0};
  app1.insert(app1.end(), tiff.begin(), tiff.end());
  const size_t length = app1.size() - 2;
  app1[2] = uchar(length >> 8), app1[3] = uchar(length);
  jpeg.insert(jpeg.begin() + 2, app1.begin(), app1.end());
  return jpeg;
}

TEST(ImageCodecs, JpegTurnedUprightAsItsExifSays) {
  cv::Mat picture(24, 40, CV_8UC3, cv::Scalar(30, 30, 30));
  picture(cv::Rect(0, 0, 12, 8)).setTo(cv::Scalar(250, 250, 250));  // a bright corner
  std::vector<uchar> plain;
  ASSERT_TRUE(cv::imencode(".jpg", picture, plain, {cv::IMWRITE_JPEG_QUALITY, 95}));
  for (int orientation = 1; orientation <= 8; ++orientation) {
    for (const bool motorola : {false, true}) {
      const std::vector<uchar> bytes = with_orientation(plain, orientation, motorola);
      const std::string what = "orientation " + std::to_string(orientation) +
                               (motorola ? " (big-endian)" : " (little-endian)");
      expect_as_opencv(bytes, what);
      const cv::Mat upright = mien::decode_image(bytes.data(), bytes.size(), cv::IMREAD_COLOR);
      EXPECT_EQ(upright.cols, orientation >= 5 ? 24 : 40) << what;
    }
  }
}

TEST(ImageCodecs, OtherFormatsThroughOpenCvsModule) {
  ASSERT_FALSE(mien::opencv_codecs_module_path().empty());
  const cv::Mat m = noise(21, 18, CV_8UC3, 9);
  for (const char* ext : {".bmp", ".tiff", ".ppm", ".webp"}) {
    std::vector<uchar> bytes;
    ASSERT_TRUE(cv::imencode(ext, m, bytes)) << ext;
    expect_as_opencv(bytes, ext);
  }
}

TEST(ImageCodecs, BrokenBytesGiveNoImageAndAReason) {
  std::vector<uchar> png;
  ASSERT_TRUE(cv::imencode(".png", noise(30, 30, CV_8UC3, 2), png));
  for (const size_t keep : {size_t(8), size_t(40), png.size() / 2}) {
    std::string why;
    EXPECT_TRUE(mien::decode_image(png.data(), keep, cv::IMREAD_COLOR, &why).empty()) << keep;
    EXPECT_FALSE(why.empty()) << keep;
  }
  std::vector<uchar> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", noise(30, 30, CV_8UC3, 2), jpeg));
  jpeg.resize(20);
  std::string why;
  EXPECT_TRUE(mien::decode_image(jpeg.data(), jpeg.size(), cv::IMREAD_COLOR, &why).empty());
  EXPECT_FALSE(why.empty());
  const std::vector<uchar> text = {'n', 'o', 't', ' ', 'a', 'n', ' ', 'i', 'm', 'a', 'g', 'e'};
  EXPECT_TRUE(mien::decode_image(text.data(), text.size(), cv::IMREAD_COLOR).empty());
}

TEST(ImageCodecs, EncodedImagesReadBackTheSame) {
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3}) {
    const cv::Mat m = noise(19, 27, type, 11);
    for (const int level : {0, 1, 6, 9}) {
      const std::vector<uchar> png = mien::encode_png(m, level);
      expect_same(cv::imdecode(png, cv::IMREAD_UNCHANGED), m,
                  "PNG level " + std::to_string(level) + " of type " + std::to_string(type));
    }
  }
  // JPEG: the same file as OpenCV's encoder writes at the same quality.
  const cv::Mat picture = noise(33, 41, CV_8UC3, 12);
  for (const int quality : {50, 88, 100}) {
    std::vector<uchar> theirs;
    ASSERT_TRUE(cv::imencode(".jpg", picture, theirs, {cv::IMWRITE_JPEG_QUALITY, quality}));
    EXPECT_EQ(mien::encode_jpeg(picture, quality), theirs) << quality;
  }
  cv::Mat with_alpha;
  cv::cvtColor(picture, with_alpha, cv::COLOR_BGR2BGRA);
  EXPECT_EQ(mien::encode_jpeg(with_alpha, 88), mien::encode_jpeg(picture, 88));
  EXPECT_THROW(mien::encode_png(cv::Mat(4, 4, CV_32F), 1), mien::InvalidArgument);
  EXPECT_THROW(mien::encode_png(picture, 10), mien::InvalidArgument);
  EXPECT_THROW(mien::encode_jpeg(cv::Mat(4, 4, CV_16U), 88), mien::InvalidArgument);
  EXPECT_THROW(mien::encode_jpeg(picture, 0), mien::InvalidArgument);
}

TEST(ImageBuffers, LargeBuffersAreReusedAndHoldWhatIsWritten) {
  cv::MatAllocator* before = cv::Mat::getDefaultAllocator();
  mien::use_pooled_image_buffers();
  const uchar* first = nullptr;
  {
    cv::Mat big(1024, 1024, CV_32F, cv::Scalar(0.25));
    first = big.data;
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(first) % (std::uintptr_t(2) << 20), 0u);
    EXPECT_TRUE(big.isContinuous());
  }
  cv::Mat again(1000, 1040, CV_32F);  // a little smaller: the idle block serves it
  EXPECT_EQ(again.data, first);
  const cv::Mat small(10, 10, CV_8U, cv::Scalar(3));  // below 1 MiB: fastMalloc's
  EXPECT_EQ(cv::sum(small)[0], 300.0);
  // What OpenCV computes in pooled buffers is what it computes in its own.
  const cv::Mat source = noise(700, 900, CV_8UC3, 4);
  cv::Mat pooled;
  cv::GaussianBlur(source, pooled, {0, 0}, 3.0);
  cv::Mat::setDefaultAllocator(before);
  cv::Mat own;
  cv::GaussianBlur(source, own, {0, 0}, 3.0);
  EXPECT_EQ(cv::norm(pooled, own, cv::NORM_INF), 0.0);
}

}  // namespace
