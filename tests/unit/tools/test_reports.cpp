// What the tools' reports and plots carry: the run header (options, defaults, input digests) and
// the SVG of a plot (its curves, its legend beside the frame).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "mien/core/error.hpp"
#include "mien/core/version.hpp"
#include "parsed_options.hpp"
#include "plot.hpp"
#include "report_header.hpp"
#include "synthetic.hpp"

namespace cli = mien::cli;
namespace po = boost::program_options;

namespace {

TEST(ReportHeader, RecordsTheOptionsTheDefaultsAndTheInputsDigests) {
  const std::string dir = mien::test::temp_dir("report_header");
  std::ofstream(dir + "/list.txt") << "a.jpg\n";
  std::filesystem::create_directories(dir + "/set/sub");
  std::ofstream(dir + "/set/sub/x.pts") << "12345";
  std::string list, out, scheme;
  double mu = 1.0;
  int threads = 0;
  po::options_description desc;
  desc.add_options()("list", po::value(&list))("set", po::value<std::vector<std::string>>())(
      "out", po::value(&out))("mu", po::value(&mu)->default_value(1.0))(
      "threads", po::value(&threads)->default_value(0))("scheme", po::value(&scheme));
  const auto vm =
      mien::test::parsed_options(desc, {"--list", dir + "/list.txt", "--set", dir + "/set", "--out",
                                        dir + "/o", "--scheme", "ibug68", "--threads", "2"});
  const auto h = cli::report_header("mien-test", vm, {"list", "set", "scheme"});
  EXPECT_EQ(h["tool"], "mien-test");
  EXPECT_EQ(h["version"], mien::version());
  EXPECT_EQ(h["commit"], mien::git_commit());
  EXPECT_TRUE(std::regex_match(h["created"].get<std::string>(),
                               std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")));
  EXPECT_EQ(h["options"]["mu"], 1.0);
  EXPECT_EQ(h["options"]["scheme"], "ibug68");
  EXPECT_FALSE(h["options"].contains("out"));      // where, not what
  EXPECT_FALSE(h["options"].contains("threads"));  // how fast, not what
  EXPECT_EQ(h["defaulted"], nlohmann::json::array({"mu"}));
  EXPECT_EQ(h["inputs"][dir + "/list.txt"], cli::path_digest(dir + "/list.txt"));
  EXPECT_EQ(h["inputs"][dir + "/set"].get<std::string>().rfind("listing:", 0), 0u);
  EXPECT_FALSE(h["inputs"].contains("ibug68"));  // a shipped name, no path
  // A file's digest follows its bytes; a folder's follows its files' names and sizes.
  const std::string before = cli::path_digest(dir + "/set");
  std::ofstream(dir + "/set/sub/x.pts") << "123456";
  EXPECT_NE(cli::path_digest(dir + "/set"), before);
  const std::string list_digest = cli::path_digest(dir + "/list.txt");
  std::ofstream(dir + "/list.txt") << "b.jpg\n";
  EXPECT_NE(cli::path_digest(dir + "/list.txt"), list_digest);
  EXPECT_THROW(cli::path_digest(dir + "/none"), mien::IoError);
}

TEST(PlotSvg, DrawsEveryCurveAndKeepsTheLegendRightOfTheFrame) {
  cli::Curve a{"first <curve>", {0.0, 0.5, 1.0}, {0.0, 0.6, 1.0}};
  cli::Curve b{"second", {0.0, 1.0}, {0.2, 0.9}};
  cli::PlotSpec spec;
  spec.title = "t";
  const std::string svg = cli::plot_curves_svg({a, b}, spec);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  std::smatch m;
  const std::regex polyline("<polyline");
  EXPECT_EQ(
      std::distance(std::sregex_iterator(svg.begin(), svg.end(), polyline), std::sregex_iterator()),
      2);
  EXPECT_NE(svg.find("first &lt;curve&gt;"), std::string::npos);  // escaped
  // The frame ends at spec.width - 20; the legend's lines start beyond it.
  ASSERT_TRUE(std::regex_search(svg, m, std::regex(R"re(<rect x="90" y="50" width="(\d+))re")));
  const int frame_right = 90 + std::stoi(m[1]);
  const std::regex legend(
      R"re(<line x1="(\d+)" y1="\d+" x2="\d+" y2="\d+" stroke="#[0-9a-f]+" stroke-width="3")re");
  int legends = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), legend); it != std::sregex_iterator();
       ++it, ++legends)
    EXPECT_GT(std::stoi((*it)[1]), frame_right);
  EXPECT_EQ(legends, 2);
  // The PNG of the same plot is as wide as the SVG says.
  const cv::Mat png = cli::plot_curves({a, b}, spec);
  ASSERT_TRUE(std::regex_search(svg, m, std::regex(R"re(width="(\d+)" height="(\d+)")re")));
  EXPECT_EQ(png.cols, std::stoi(m[1]));
  EXPECT_EQ(png.rows, std::stoi(m[2]));
  EXPECT_GT(png.cols, spec.width);
  const std::string dir = mien::test::temp_dir("plot_svg");
  cli::write_plot(dir + "/p.png", {a}, spec);
  EXPECT_TRUE(std::filesystem::exists(dir + "/p.svg"));
  EXPECT_THROW(cli::write_plot(dir + "/p.jpg", {a}, spec), mien::InvalidArgument);
}

}  // namespace
