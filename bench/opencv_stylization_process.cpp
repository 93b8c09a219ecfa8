// The comparison for a one-shot mien-stylize (bench_process.cpp): OpenCV's own NPR filter as a
// whole program, read, cv::stylization with its defaults, PNG written at zlib level 1.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/photo.hpp>

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  const cv::Mat in = cv::imread(argv[1], cv::IMREAD_COLOR);
  if (in.empty()) return 1;
  cv::Mat out;
  cv::stylization(in, out);
  return cv::imwrite(argv[2], out, {cv::IMWRITE_PNG_COMPRESSION, 1}) ? 0 : 1;
}
