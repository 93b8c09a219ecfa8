// Line plots for papers (CED curves, ablation curves): labelled axes with units, ticks, grid and
// a legend to the right of the curves (never over them), as a PNG drawn with OpenCV and as an SVG
// of the same layout for a paper's vector figures.
#pragma once

#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace mien::cli {

struct Curve {
  std::string label;
  std::vector<double> x, y;
};

struct PlotSpec {
  std::string title, x_label, y_label;
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;
  int width = 900, height = 640;
};

// spec.width is the plot's without the legend; the legend's column is added to it.
cv::Mat plot_curves(const std::vector<Curve>& curves, const PlotSpec& spec);
std::string plot_curves_svg(const std::vector<Curve>& curves, const PlotSpec& spec);

// Writes the plot as PNG to `png_path` and as SVG beside it (the same name ending in .svg),
// atomically. Throws InvalidArgument when `png_path` does not end in .png.
void write_plot(const std::string& png_path, const std::vector<Curve>& curves,
                const PlotSpec& spec);

// Writes a PNG atomically; throws IoError.
void write_png(const std::string& path, const cv::Mat& image);
// PNG, or JPEG (quality 88) for a .jpg/.jpeg path; atomic. Throws InvalidArgument for another
// extension (check_image_path says so before any work).
void write_image(const std::string& path, const cv::Mat& image);
void check_image_path(const std::string& path);

}  // namespace mien::cli
