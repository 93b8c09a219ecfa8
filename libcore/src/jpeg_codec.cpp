// JPEG through libjpeg(-turbo), with the settings OpenCV's JPEG decoder and encoder use
// (modules/imgcodecs/src/grfmt_jpeg.cpp, OpenCV 4.6): libjpeg's defaults, BGR or grey out, so that
// the pixels are cv::imdecode's. libjpeg reports errors by longjmp: every function with a setjmp
// holds only C objects.
// jpeglib.h uses size_t and FILE without declaring them: a build without unity batches failed.
// clang-format off
#include <cstddef>
#include <cstdio>
#include <jpeglib.h>
// clang-format on

#include <csetjmp>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>  // the IMREAD_* flags only (an enum: nothing is linked)

#include "codecs.hpp"
#include "mien/core/error.hpp"

namespace mien::detail {
namespace {

struct ErrorManager {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char text[JMSG_LENGTH_MAX];
};

void on_error(j_common_ptr info) {
  auto* e = reinterpret_cast<ErrorManager*>(info->err);
  e->manager.format_message(info, e->text);
  std::longjmp(e->jump, 1);
}

// libjpeg's warnings ("Corrupt JPEG data: N extraneous bytes") would go to stderr beside the
// tool's own lines; the pixels are decoded all the same, and a cut-off file is refused before
// (jpeg_check.hpp).
void on_message(j_common_ptr, int) {}

void use_errors(jpeg_error_mgr& manager) {
  jpeg_std_error(&manager);
  manager.error_exit = on_error;
  manager.emit_message = on_message;
}

constexpr unsigned kApp1 = JPEG_APP0 + 1;

struct Decompressor {
  jpeg_decompress_struct info;
  ErrorManager errors;
  bool made = false;
  ~Decompressor() {
    if (made) jpeg_destroy_decompress(&info);
  }
};

// Reads the header; `components` gets the colour components, `orientation` the EXIF one.
bool read_header(Decompressor& d, const std::uint8_t* data, std::size_t size, int* components,
                 int* orientation) {
  if (setjmp(d.errors.jump)) return false;
  jpeg_create_decompress(&d.info);
  d.made = true;
  jpeg_mem_src(&d.info, data, static_cast<unsigned long>(size));
  jpeg_save_markers(&d.info, kApp1, 0xFFFF);
  jpeg_read_header(&d.info, TRUE);
  *components = d.info.num_components;
  for (jpeg_saved_marker_ptr m = d.info.marker_list; m != nullptr; m = m->next) {
    if (m->marker != kApp1) continue;
    if (const auto o = exif_orientation(m->data, m->data_length)) {
      *orientation = *o;
      break;
    }
  }
  return true;
}

bool read_rows(Decompressor& d, bool colour, unsigned char** rows, int height) {
  if (setjmp(d.errors.jump)) return false;
  d.info.out_color_space = colour ? JCS_EXT_BGR : JCS_GRAYSCALE;
  jpeg_start_decompress(&d.info);
  while (int(d.info.output_scanline) < height) {
    const int y = int(d.info.output_scanline);
    if (jpeg_read_scanlines(&d.info, rows + y, JDIMENSION(height - y)) == 0) break;
  }
  jpeg_finish_decompress(&d.info);
  return true;
}

struct Compressor {
  jpeg_compress_struct info;
  ErrorManager errors;
  unsigned char* out = nullptr;
  unsigned long size = 0;
  bool made = false;
  ~Compressor() {
    if (made) jpeg_destroy_compress(&info);
    std::free(out);
  }
};

bool write_rows(Compressor& c, int width, int height, int channels, int quality,
                unsigned char** rows) {
  if (setjmp(c.errors.jump)) return false;
  jpeg_create_compress(&c.info);
  c.made = true;
  jpeg_mem_dest(&c.info, &c.out, &c.size);
  c.info.image_width = JDIMENSION(width);
  c.info.image_height = JDIMENSION(height);
  c.info.input_components = channels;
  c.info.in_color_space = channels == 1   ? JCS_GRAYSCALE
                          : channels == 3 ? JCS_EXT_BGR
                                          : JCS_EXT_BGRX;
  jpeg_set_defaults(&c.info);
  jpeg_set_quality(&c.info, quality, TRUE);
  jpeg_start_compress(&c.info, TRUE);
  while (int(c.info.next_scanline) < height) {
    const int y = int(c.info.next_scanline);
    jpeg_write_scanlines(&c.info, rows + y, JDIMENSION(height - y));
  }
  jpeg_finish_compress(&c.info);
  return true;
}

}  // namespace

Decoded decode_jpeg(const std::uint8_t* data, std::size_t size, int flags, int& orientation) {
  Decoded result;
  orientation = 1;
  if (flags != cv::IMREAD_COLOR && flags != cv::IMREAD_GRAYSCALE && flags != cv::IMREAD_UNCHANGED) {
    result.unsupported = true;
    return result;
  }
  Decompressor d;
  d.info.err = &d.errors.manager;
  use_errors(d.errors.manager);
  int components = 0;
  if (!read_header(d, data, size, &components, &orientation)) {
    result.error = d.errors.text;
    return result;
  }
  if (components != 1 && components != 3) {  // CMYK and YCCK: OpenCV's conversion
    result.unsupported = true;
    return result;
  }
  const bool colour =
      flags == cv::IMREAD_COLOR || (flags == cv::IMREAD_UNCHANGED && components == 3);
  cv::Mat image(int(d.info.image_height), int(d.info.image_width), colour ? CV_8UC3 : CV_8UC1);
  std::vector<unsigned char*> rows = row_pointers(image);
  if (!read_rows(d, colour, rows.data(), image.rows)) {
    result.error = d.errors.text;
    return result;
  }
  if (int(d.info.output_scanline) < image.rows) {
    result.error = "the image data ends early";
    return result;
  }
  result.image = image;
  return result;
}

std::vector<std::uint8_t> encode_jpeg(const cv::Mat& image, int quality) {
  check(quality >= 1 && quality <= 100, "encode_jpeg", "quality", quality, "1..100");
  const int cn = image.channels();
  if (image.empty() || image.depth() != CV_8U || (cn != 1 && cn != 3 && cn != 4))
    throw InvalidArgument("encode_jpeg: the image must be 8-bit with 1, 3 or 4 channels");
  Compressor c;
  c.info.err = &c.errors.manager;
  use_errors(c.errors.manager);
  std::vector<unsigned char*> rows = row_pointers(image);
  if (!write_rows(c, image.cols, image.rows, cn, quality, rows.data()))
    throw InvalidArgument(std::string("encode_jpeg: ") + c.errors.text);
  return std::vector<std::uint8_t>(c.out, c.out + c.size);
}

}  // namespace mien::detail
