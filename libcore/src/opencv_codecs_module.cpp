// libmien_opencv_codecs: OpenCV's imgcodecs behind one C function, loaded by libmien_core only
// when a file is in a format it does not decode itself (opencv_codecs.cpp): linking imgcodecs
// into every program costs each process 0.16 s of loading 140 libraries.
#include <opencv2/imgcodecs.hpp>

extern "C" __attribute__((visibility("default"))) bool mien_opencv_decode(const unsigned char* data,
                                                                          std::size_t size,
                                                                          int flags,
                                                                          cv::Mat* out) noexcept {
  try {
    const cv::Mat bytes(1, int(size), CV_8U, const_cast<unsigned char*>(data));
    *out = cv::imdecode(bytes, flags);
    return !out->empty();
  } catch (...) {  // cv::Exception for a damaged file, std::bad_alloc: both a failed decode
    out->release();
    return false;
  }
}
