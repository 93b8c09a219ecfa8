#include "plot.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "mien/core/atomic_file.hpp"
#include "mien/core/error.hpp"
#include "mien/core/image_codecs.hpp"
#include "mien/core/xml_text.hpp"

namespace mien::cli {
namespace {

const cv::Scalar kColours[] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
                               {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {127, 127, 127}};
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

std::string tick_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

double nice_step(double range) {
  const double raw = range / 6.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (raw <= m * mag) return m * mag;
  }
  return 10.0 * mag;
}

// The tick values of an axis: multiples of a "nice" step, by integer index so that the loop ends
// whatever the range (a step below the values' precision once made it endless).
std::vector<double> axis_ticks(double lo, double hi) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && hi > lo))
    throw InvalidArgument("plot: the axis range [" + format_number(lo) + ", " + format_number(hi) +
                          "] is empty or not finite");
  const double step = nice_step(hi - lo);
  const double first = std::ceil(lo / step), last = std::floor(hi / step + 1e-9);
  std::vector<double> out;
  for (double k = first; k <= last && out.size() < 50; k += 1.0) out.push_back(k * step);
  return out;
}

void centred_text(cv::Mat& img, const std::string& s, cv::Point centre, double scale, int thick) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, thick, &base);
  cv::putText(img, s, {centre.x - sz.width / 2, centre.y + sz.height / 2}, kFont, scale,
              cv::Scalar::all(0), thick, cv::LINE_AA);
}

// Where everything of a plot goes, in pixels: shared by the PNG and the SVG.
struct Layout {
  cv::Size size;
  cv::Rect area;     // the curves' frame
  int legend_x = 0;  // the legend's left edge, right of the frame
  static constexpr int kLegendRow = 22, kLegendLine = 30;
};

constexpr double kLegendFontScale = 0.5;

Layout layout_of(const std::vector<Curve>& curves, const PlotSpec& spec) {
  const int left = 90, right = 20, top = 50, bottom = 75;
  int legend = 0;
  for (const auto& c : curves) {
    int base = 0;
    legend = std::max(legend, cv::getTextSize(c.label, kFont, kLegendFontScale, 1, &base).width);
  }
  Layout l;
  const int legend_width = curves.empty() ? 0 : legend + Layout::kLegendLine + 30;
  l.size = cv::Size(spec.width + legend_width, spec.height);
  l.area = cv::Rect(left, top, spec.width - left - right, spec.height - top - bottom);
  l.legend_x = l.area.x + l.area.width + 20;
  return l;
}

cv::Point2d to_pixels(const Layout& l, const PlotSpec& spec, double x, double y) {
  const double fx = (x - spec.x_min) / (spec.x_max - spec.x_min);
  const double fy = (y - spec.y_min) / (spec.y_max - spec.y_min);
  return {l.area.x + fx * l.area.width, l.area.y + l.area.height - fy * l.area.height};
}

std::string svg_colour(const cv::Scalar& bgr) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", int(bgr[2]), int(bgr[1]), int(bgr[0]));
  return buf;
}

}  // namespace

cv::Mat plot_curves(const std::vector<Curve>& curves, const PlotSpec& spec) {
  const Layout l = layout_of(curves, spec);
  const cv::Rect& area = l.area;
  cv::Mat img(l.size, CV_8UC3, cv::Scalar::all(255));
  auto to_px = [&](double x, double y) { return to_pixels(l, spec, x, y); };
  for (double x : axis_ticks(spec.x_min, spec.x_max)) {
    const cv::Point2d p = to_px(x, spec.y_min);
    cv::line(img, p, cv::Point2d(p.x, area.y), cv::Scalar::all(225), 1);
    centred_text(img, tick_label(x), {int(p.x), area.y + area.height + 18}, 0.5, 1);
  }
  for (double y : axis_ticks(spec.y_min, spec.y_max)) {
    const cv::Point2d p = to_px(spec.x_min, y);
    cv::line(img, p, cv::Point2d(area.x + area.width, p.y), cv::Scalar::all(225), 1);
    const std::string s = tick_label(y);
    int base = 0;
    const cv::Size sz = cv::getTextSize(s, kFont, 0.5, 1, &base);
    cv::putText(img, s, {area.x - sz.width - 8, int(p.y) + sz.height / 2}, kFont, 0.5,
                cv::Scalar::all(0), 1, cv::LINE_AA);
  }
  cv::rectangle(img, area, cv::Scalar::all(0), 1);
  centred_text(img, spec.title, {l.size.width / 2, 22}, 0.65, 2);
  centred_text(img, spec.x_label, {area.x + area.width / 2, spec.height - 25}, 0.6, 1);
  {
    // y label, drawn horizontally then rotated.
    int base = 0;
    const cv::Size sz = cv::getTextSize(spec.y_label, kFont, 0.6, 1, &base);
    cv::Mat label(sz.height + 10, sz.width + 10, CV_8UC3, cv::Scalar::all(255));
    cv::putText(label, spec.y_label, {5, sz.height + 3}, kFont, 0.6, cv::Scalar::all(0), 1,
                cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = std::max(0, area.y + area.height / 2 - rotated.rows / 2);
    const int h = std::min(rotated.rows, img.rows - y0);
    rotated(cv::Rect(0, 0, rotated.cols, h)).copyTo(img(cv::Rect(8, y0, rotated.cols, h)));
  }
  cv::Mat plot_area = img(area);
  for (size_t c = 0; c < curves.size(); ++c) {
    const cv::Scalar colour = kColours[c % 8];
    std::vector<cv::Point> pts;
    for (size_t i = 0; i < curves[c].x.size() && i < curves[c].y.size(); ++i) {
      const cv::Point2d p = to_px(curves[c].x[i], curves[c].y[i]) - cv::Point2d(area.x, area.y);
      pts.emplace_back(int(std::lround(p.x * 16)), int(std::lround(p.y * 16)));
    }
    if (pts.size() >= 2) {
      cv::polylines(plot_area, pts, false, colour, 2, cv::LINE_AA, 4);
    }
    const int ly = area.y + 10 + int(c) * Layout::kLegendRow;
    cv::line(img, {l.legend_x, ly}, {l.legend_x + Layout::kLegendLine, ly}, colour, 3);
    cv::putText(img, curves[c].label, {l.legend_x + Layout::kLegendLine + 8, ly + 5}, kFont,
                kLegendFontScale, cv::Scalar::all(0), 1, cv::LINE_AA);
  }
  return img;
}

std::string plot_curves_svg(const std::vector<Curve>& curves, const PlotSpec& spec) {
  const Layout l = layout_of(curves, spec);
  const cv::Rect& a = l.area;
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  auto text = [&](double x, double y, const std::string& s, const char* anchor, int size,
                  const std::string& extra = "") {
    o << "<text x=\"" << x << "\" y=\"" << y << "\" text-anchor=\"" << anchor << "\" font-size=\""
      << size << "\"" << extra << ">" << xml_escaped(s) << "</text>\n";
  };
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << l.size.width << "\" height=\""
    << l.size.height << "\" viewBox=\"0 0 " << l.size.width << " " << l.size.height
    << "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (double x : axis_ticks(spec.x_min, spec.x_max)) {
    const cv::Point2d p = to_pixels(l, spec, x, spec.y_min);
    o << "<line x1=\"" << p.x << "\" y1=\"" << a.y << "\" x2=\"" << p.x << "\" y2=\""
      << a.y + a.height << "\" stroke=\"#e1e1e1\"/>\n";
    text(p.x, a.y + a.height + 22, tick_label(x), "middle", 13);
  }
  for (double y : axis_ticks(spec.y_min, spec.y_max)) {
    const cv::Point2d p = to_pixels(l, spec, spec.x_min, y);
    o << "<line x1=\"" << a.x << "\" y1=\"" << p.y << "\" x2=\"" << a.x + a.width << "\" y2=\""
      << p.y << "\" stroke=\"#e1e1e1\"/>\n";
    text(a.x - 8, p.y + 4, tick_label(y), "end", 13);
  }
  o << "<rect x=\"" << a.x << "\" y=\"" << a.y << "\" width=\"" << a.width << "\" height=\""
    << a.height << "\" fill=\"none\" stroke=\"black\"/>\n";
  text(l.size.width / 2.0, 28, spec.title, "middle", 17, " font-weight=\"bold\"");
  text(a.x + a.width / 2.0, spec.height - 20, spec.x_label, "middle", 15);
  const double yc = a.y + a.height / 2.0;
  text(24, yc, spec.y_label, "middle", 15,
       " transform=\"rotate(-90 24 " + std::to_string(yc) + ")\"");
  o << "<clipPath id=\"frame\"><rect x=\"" << a.x << "\" y=\"" << a.y << "\" width=\"" << a.width
    << "\" height=\"" << a.height << "\"/></clipPath>\n";
  for (size_t c = 0; c < curves.size(); ++c) {
    const std::string colour = svg_colour(kColours[c % 8]);
    o << "<polyline clip-path=\"url(#frame)\" fill=\"none\" stroke=\"" << colour
      << "\" stroke-width=\"2\" points=\"";
    for (size_t i = 0; i < curves[c].x.size() && i < curves[c].y.size(); ++i) {
      const cv::Point2d p = to_pixels(l, spec, curves[c].x[i], curves[c].y[i]);
      o << (i ? " " : "") << p.x << "," << p.y;
    }
    o << "\"/>\n";
    const int ly = a.y + 10 + int(c) * Layout::kLegendRow;
    o << "<line x1=\"" << l.legend_x << "\" y1=\"" << ly << "\" x2=\""
      << l.legend_x + Layout::kLegendLine << "\" y2=\"" << ly << "\" stroke=\"" << colour
      << "\" stroke-width=\"3\"/>\n";
    text(l.legend_x + Layout::kLegendLine + 8, ly + 5, curves[c].label, "start", 13);
  }
  o << "</svg>\n";
  return o.str();
}

void write_plot(const std::string& png_path, const std::vector<Curve>& curves,
                const PlotSpec& spec) {
  const std::filesystem::path p(png_path);
  if (p.extension() != ".png")
    throw InvalidArgument(png_path + ": a plot is written as .png (and .svg beside it)");
  std::filesystem::path svg = p;
  svg.replace_extension(".svg");
  write_png(png_path, plot_curves(curves, spec));
  write_text_atomically(svg.string(), plot_curves_svg(curves, spec));
}

void write_png(const std::string& path, const cv::Mat& image) {
  // zlib level 1: a third of the default's time for files about a tenth larger.
  const std::vector<std::uint8_t> bytes = encode_png(image, 1);
  write_text_atomically(path, std::string(bytes.begin(), bytes.end()));
}

namespace {

// The lower-case extension of an image path we can write; throws InvalidArgument for another.
std::string image_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg")
    throw InvalidArgument(path + ": cannot write images as '" + ext + "' (.png, .jpg)");
  return ext;
}

}  // namespace

void check_image_path(const std::string& path) { image_extension(path); }

void write_image(const std::string& path, const cv::Mat& image) {
  if (image_extension(path) == ".png") return write_png(path, image);
  const std::vector<std::uint8_t> bytes = encode_jpeg(image, 88);
  write_text_atomically(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace mien::cli
