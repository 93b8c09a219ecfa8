// Real faces: the default portrait (style "portrait") keeps the person's tone, flattens fine skin
// texture, keeps the long outlines' contrast and makes no halo, on light and dark skin (London,
// its face_eth column) and on the small Yale faces. Measured inside the hull of the hand-placed
// landmarks with portrait_metrics (docs/design-notes.md, "The portrait filter").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "mien/core/image_io.hpp"
#include "mien/shape/landmark_io.hpp"
#include "mien/stylize/portrait_filter.hpp"
#include "mien/stylize/portrait_metrics.hpp"
#include "synthetic.hpp"

using namespace mien;

namespace {

stylize::PortraitMetrics measure(const std::string& image, const std::string& pts) {
  const cv::Mat photo = read_image(image, cv::IMREAD_COLOR);
  const cv::Mat portrait = stylize::stylize(photo).image;
  return stylize::measure_portrait(
      photo, portrait, stylize::face_hull_mask(photo.size(), shape::read_pts(pts).to_cv()));
}

// The London subjects whose face_eth is black, from london_info.csv.
std::set<std::string> dark_skinned(const std::string& london) {
  std::set<std::string> ids;
  std::ifstream in(london + "/london_info.csv");
  std::string line;
  while (std::getline(in, line))
    if (line.size() > 4 && line.find(",black") != std::string::npos) ids.insert(line.substr(0, 3));
  return ids;
}

}  // namespace

// Every fourth neutral London face and every dark-skinned one: tone within 3 grey levels, fine
// texture in flat places at most 0.35 of the input's, the strongest edges' contrast at least
// 0.99 of the input's on each face (the least of all 140 London photos 1.003 with c2 2.7,
// 2026-12-24: 0.01 for another machine's rounding) and 1.0 on average, no halo pixel.
TEST(PortraitData, LondonFacesKeepTheirToneAndLoseTheirTexture) {
  const std::string root = test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset";
  const std::string london = root + "/london";
  const auto dark = dark_skinned(london);
  ASSERT_GE(dark.size(), 10u);
  double edge_sum = 0;
  int faces = 0, dark_faces = 0, index = 0;
  std::vector<std::string> images;
  for (const auto& e : std::filesystem::directory_iterator(london + "/neutral"))
    if (e.path().extension() == ".jpg") images.push_back(e.path().string());
  std::sort(images.begin(), images.end());
  for (const auto& image : images) {
    const std::string id = std::filesystem::path(image).stem().string();
    const bool is_dark = dark.count(id) > 0;
    if (index++ % 4 != 0 && !is_dark) continue;
    const auto m = measure(image, image.substr(0, image.size() - 4) + ".pts");
    EXPECT_LE(m.tone_shift, 3.0) << image;
    EXPECT_LE(m.flat_texture, 0.35) << image;
    EXPECT_GE(m.edge_contrast, 0.99) << image;
    EXPECT_EQ(m.halo_fraction, 0.0) << image;
    edge_sum += m.edge_contrast;
    ++faces;
    dark_faces += is_dark;
  }
  EXPECT_GE(dark_faces, 8);  // 9 of the 13 dark-skinned subjects have a neutral photo
  EXPECT_GE(edge_sum / faces, 1.0);
}

// The small Yale faces (320 x 243): tone and edges as on London. (Fine texture is not asserted
// there: at this size the 2-px texture band holds the features themselves.)
TEST(PortraitData, SmallYaleFacesKeepTheirTone) {
  const std::string root = test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset";
  int faces = 0;
  for (const char* expression : {"normal", "happy", "surprised"}) {
    for (int s = 1; s <= 15; s += 2) {
      char stem[64];
      std::snprintf(stem, sizeof stem, "%s/yale/subject%02d_%s", root.c_str(), s, expression);
      if (!std::filesystem::exists(std::string(stem) + ".pts")) continue;
      const auto m = measure(std::string(stem) + ".png", std::string(stem) + ".pts");
      EXPECT_LE(m.tone_shift, 3.0) << stem;
      EXPECT_GE(m.edge_contrast, 1.0) << stem;
      EXPECT_EQ(m.halo_fraction, 0.0) << stem;
      ++faces;
    }
  }
  EXPECT_GE(faces, 15);
}
