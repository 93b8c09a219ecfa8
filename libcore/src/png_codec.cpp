// PNG through libpng, with the transforms OpenCV's PNG decoder sets for the same flags
// (modules/imgcodecs/src/grfmt_png.cpp, OpenCV 4.6), so that the pixels are cv::imdecode's.
// libpng reports errors by longjmp: every function with a setjmp holds only C objects, and the
// C++ objects (the image, the row pointers) are made between those calls.
#include <png.h>
#include <zlib.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <opencv2/imgcodecs.hpp>  // the IMREAD_* flags only (an enum: nothing is linked)

#include "codecs.hpp"
#include "mien/core/error.hpp"

namespace mien::detail {
namespace {

struct Failure {
  char text[200] = "";
};

void on_error(png_structp png, png_const_charp message) {
  auto* failure = static_cast<Failure*>(png_get_error_ptr(png));
  std::snprintf(failure->text, sizeof failure->text, "%s", message);
  png_longjmp(png, 1);
}

// Warnings (an unknown ancillary chunk, a bad gamma value) do not change the pixels.
void on_warning(png_structp, png_const_charp) {}

struct Source {
  const std::uint8_t* data;
  std::size_t size, position;
};

void read_bytes(png_structp png, png_bytep out, std::size_t count) {
  auto* source = static_cast<Source*>(png_get_io_ptr(png));
  if (count > source->size - source->position) png_error(png, "the file ends inside the image");
  std::memcpy(out, source->data + source->position, count);
  source->position += count;
}

struct ReadStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~ReadStructs() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

// Reads the header and asks libpng for the pixels `flags` wants; `type` gets their cv type.
bool read_header(png_structp png, png_infop info, int flags, int* type) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  const int depth = png_get_bit_depth(png, info);
  const int colour = png_get_color_type(png, info);
  int channels = 1;
  if (flags == cv::IMREAD_COLOR) {
    channels = 3;
  } else if (flags == cv::IMREAD_UNCHANGED) {
    png_bytep alpha = nullptr;
    int transparent = 0;
    png_color_16p key = nullptr;
    if (colour == PNG_COLOR_TYPE_RGB || colour == PNG_COLOR_TYPE_PALETTE) {
      png_get_tRNS(png, info, &alpha, &transparent, &key);
      channels = transparent > 0 ? 4 : 3;
    } else if (colour == PNG_COLOR_TYPE_GRAY_ALPHA || colour == PNG_COLOR_TYPE_RGB_ALPHA) {
      channels = 4;
    }
  }
  const bool sixteen = depth == 16 && flags == cv::IMREAD_UNCHANGED;
  if (depth == 16 && !sixteen) png_set_strip_16(png);
  if (sixteen) png_set_swap(png);  // PNG is big-endian; cv::Mat holds native (little-endian) words
  if (channels < 4) {
    png_set_strip_alpha(png);
  } else {
    png_set_tRNS_to_alpha(png);
  }
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((colour & PNG_COLOR_MASK_COLOR) == 0 && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if ((colour & PNG_COLOR_MASK_COLOR) != 0 && channels > 1) {
    png_set_bgr(png);
  } else if (channels > 1) {
    png_set_gray_to_rgb(png);
  } else {
    png_set_rgb_to_gray(png, 1, 0.299, 0.587);  // OpenCV's weights, not libpng's default
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_channels(png, info) != channels) png_error(png, "an unexpected pixel layout");
  *type = CV_MAKETYPE(sixteen ? CV_16U : CV_8U, channels);
  return true;
}

bool read_rows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

struct Sink {
  unsigned char* data = nullptr;
  std::size_t size = 0, capacity = 0;
  ~Sink() { std::free(data); }
};

void write_bytes(png_structp png, png_bytep bytes, std::size_t count) {
  auto* sink = static_cast<Sink*>(png_get_io_ptr(png));
  if (count > sink->capacity - sink->size) {
    std::size_t capacity = sink->capacity ? 2 * sink->capacity : std::size_t(1) << 16;
    while (capacity - sink->size < count) capacity *= 2;
    void* grown = std::realloc(sink->data, capacity);
    if (grown == nullptr) png_error(png, "out of memory");
    sink->data = static_cast<unsigned char*>(grown);
    sink->capacity = capacity;
  }
  std::memcpy(sink->data + sink->size, bytes, count);
  sink->size += count;
}

void flush_nothing(png_structp) {}

struct WriteStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~WriteStructs() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

bool write_rows(png_structp png, png_infop info, const cv::Mat& image, int level, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  static constexpr int kColourType[] = {0, PNG_COLOR_TYPE_GRAY, 0, PNG_COLOR_TYPE_RGB,
                                        PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_compression_level(png, level);
  if (level == 1) {
    // Each row as its difference to the row above, then zlib's run-length strategy: on a
    // megapixel portrait 15 ms and 0.32 MB, against 38 ms and 0.40 MB with libpng's adaptive
    // filter choice (measured 2026-12-17, docs/design-notes.md).
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_set_compression_strategy(png, Z_RLE);
  }
  png_set_IHDR(png, info, png_uint_32(image.cols), png_uint_32(image.rows),
               image.depth() == CV_16U ? 16 : 8, kColourType[image.channels()], PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (image.channels() > 1) png_set_bgr(png);
  if (image.depth() == CV_16U) png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

}  // namespace

Decoded decode_png(const std::uint8_t* data, std::size_t size, int flags) {
  Decoded d;
  if (flags != cv::IMREAD_COLOR && flags != cv::IMREAD_GRAYSCALE && flags != cv::IMREAD_UNCHANGED) {
    d.unsupported = true;
    return d;
  }
  Failure failure;
  Source source{data, size, 0};
  ReadStructs s;
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &failure, on_error, on_warning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.png || !s.info) {
    d.error = "out of memory";
    return d;
  }
  png_set_read_fn(s.png, &source, read_bytes);
  int type = -1;
  if (!read_header(s.png, s.info, flags, &type)) {
    d.error = failure.text;
    return d;
  }
  cv::Mat image(int(png_get_image_height(s.png, s.info)), int(png_get_image_width(s.png, s.info)),
                type);
  if (png_get_rowbytes(s.png, s.info) != image.cols * image.elemSize()) {
    d.error = "an unexpected row size";
    return d;
  }
  std::vector<png_bytep> rows = row_pointers(image);
  if (!read_rows(s.png, s.info, rows.data())) {
    d.error = failure.text;
    return d;
  }
  d.image = image;
  return d;
}

std::vector<std::uint8_t> encode_png(const cv::Mat& image, int level) {
  check(level >= 0 && level <= 9, "encode_png", "level", level, "0..9");
  const int cn = image.channels();
  if (image.empty() || (image.depth() != CV_8U && image.depth() != CV_16U) ||
      (cn != 1 && cn != 3 && cn != 4))
    throw InvalidArgument("encode_png: the image must be 8- or 16-bit with 1, 3 or 4 channels");
  Failure failure;
  WriteStructs s;
  s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &failure, on_error, on_warning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.png || !s.info) throw std::bad_alloc();
  Sink sink;
  png_set_write_fn(s.png, &sink, write_bytes, flush_nothing);
  std::vector<png_bytep> rows = row_pointers(image);
  if (!write_rows(s.png, s.info, image, level, rows.data()))
    throw InvalidArgument(std::string("encode_png: ") + failure.text);
  return std::vector<std::uint8_t>(sink.data, sink.data + sink.size);
}

}  // namespace mien::detail
