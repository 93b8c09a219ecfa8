#include "sheet.hpp"

#include <opencv2/imgproc.hpp>

namespace mien::cli {
namespace {

cv::Mat tile(const cv::Mat& m, int h) {
  cv::Mat colour = m;
  if (m.channels() == 1) cv::cvtColor(m, colour, cv::COLOR_GRAY2BGR);
  cv::Mat out;
  const int w = std::max(1, int(std::lround(double(m.cols) * h / std::max(1, m.rows))));
  cv::resize(colour, out, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  return out;
}

}  // namespace

cv::Mat figure4_sheet(const std::vector<SheetColumn>& columns, int tile_height) {
  const int gap = 8, label_h = 30;
  const bool portraits = !columns.empty() && !columns.front().portrait.empty();
  int width = gap;
  std::vector<cv::Mat> photos, drawn;
  for (const auto& c : columns) {
    photos.push_back(tile(c.photo, tile_height));
    if (portraits) drawn.push_back(tile(c.portrait, tile_height));
    width += photos.back().cols + gap;
  }
  const int rows = portraits ? 2 : 1;
  const int height = label_h + rows * (tile_height + gap) + gap;
  cv::Mat sheet(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  int x = gap;
  for (size_t i = 0; i < columns.size(); ++i) {
    const int baseline = 0;
    const cv::Size text =
        cv::getTextSize(columns[i].label, cv::FONT_HERSHEY_SIMPLEX, 0.7, 1, nullptr);
    cv::putText(sheet, columns[i].label,
                {x + (photos[i].cols - text.width) / 2, label_h - 9 + baseline},
                cv::FONT_HERSHEY_SIMPLEX, 0.7, {0, 0, 0}, 1, cv::LINE_AA);
    photos[i].copyTo(sheet(cv::Rect(x, label_h, photos[i].cols, tile_height)));
    if (portraits) {
      drawn[i].copyTo(sheet(cv::Rect(x, label_h + tile_height + gap, drawn[i].cols, tile_height)));
    }
    x += photos[i].cols + gap;
  }
  return sheet;
}

cv::Mat figure4_sheet(const portrait::PipelineResult& result) {
  const auto& frames = result.frames;
  const cv::Rect face = portrait::face_crop(frames.front().shape, frames.front().photo.size());
  std::vector<SheetColumn> columns;
  for (const auto& f : frames)
    columns.push_back({f.name, f.photo(face), f.portrait.empty() ? cv::Mat() : f.portrait(face)});
  return figure4_sheet(columns);
}

cv::Mat figure_at_width(const cv::Mat& sheet, int width) {
  if (width <= 0 || width == sheet.cols) return sheet;
  cv::Mat out;
  const int height = std::max(1, int(std::lround(double(sheet.rows) * width / sheet.cols)));
  cv::resize(sheet, out, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  return out;
}

}  // namespace mien::cli
