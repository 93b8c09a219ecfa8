// The README's first picture (docs/demo_sheet.jpg) is what the shipped models make of the demo
// face today: remade by scripts/readme_figure.sh whenever the expressions or portraits change.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mien/fap/fap_table_io.hpp"
#include "sheet.hpp"
#include "shipped.hpp"

namespace {

// The largest mean absolute difference over 16 x 16 pixel blocks: JPEG moves a block by a few
// grey levels; a changed mouth, brow or portrait moves its blocks by far more.
double worst_block_difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff, grey, blocks;
  cv::absdiff(a, b, diff);
  cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  cv::resize(grey, blocks, cv::Size(grey.cols / 16, grey.rows / 16), 0, 0, cv::INTER_AREA);
  double worst = 0;
  cv::minMaxLoc(blocks, nullptr, &worst);
  return worst;
}

cv::Mat figure(double mu) {
  const cv::Mat photo = mien::test::sample_photo("london_010_neutral.jpg", cv::IMREAD_COLOR);
  mien::portrait::PipelineOptions options;
  options.mu = {mu, mu};
  mien::portrait::Pipeline pipeline(mien::test::shipped_table(), &mien::test::shipped_model(),
                                    options);
  return mien::cli::figure_at_width(mien::cli::figure4_sheet(pipeline.run(photo)), 960);
}

TEST(ReadmeFigure, IsTheCurrentOutput) {
  const cv::Mat shipped =
      cv::imread(mien::test::source_dir() + "/docs/demo_sheet.jpg", cv::IMREAD_COLOR);
  const cv::Mat made = figure(1.0);
  ASSERT_EQ(shipped.size(), made.size()) << "remake it: scripts/readme_figure.sh";
  EXPECT_LT(worst_block_difference(made, shipped), 6.0)
      << "docs/demo_sheet.jpg is out of date: run scripts/readme_figure.sh";
  // The check can fail: a stronger expression is told apart.
  EXPECT_GT(worst_block_difference(figure(2.0), shipped), 6.0);
}

}  // namespace
