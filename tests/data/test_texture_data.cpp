// Real faces: the learned textures make the synthesised photo look more like the person's real
// expression. Leave one subject out (tables and textures learned without the held-out subject's
// landmarks and photos), mu 1, the shipped table's recipe (ibug68-extended): the lower face's
// normalised difference to the real photo, over the neutral photo's, is smaller with the textures
// than with the paper's geometry alone, on London (happy) and Yale (happy, surprised).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "mien/fap/labelled_set.hpp"
#include "mien/fap/warp_evaluation.hpp"
#include "synthetic.hpp"

using namespace mien;
using namespace mien::fap;

namespace {

// The Yale set as the manifest scripts/yale_manifest.sh writes (the six expression images).
std::string yale_manifest(const std::string& root) {
  const std::string path = test::temp_dir("yale_manifest") + "/yale.csv";
  std::ofstream out(path);
  out << "image,subject,expression\n";
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(root + "/yale"))
    if (e.path().extension() == ".png") names.push_back(e.path().string());
  std::sort(names.begin(), names.end());
  for (const auto& f : names) {
    const std::string stem = std::filesystem::path(f).stem().string();
    const auto cut = stem.find('_');
    const std::string expression = stem.substr(cut + 1);
    for (const char* kept : {"normal", "happy", "sad", "surprised", "sleepy", "wink"})
      if (expression == kept) out << f << "," << stem.substr(0, cut) << "," << expression << "\n";
  }
  return path;
}

// The lower face's and the eyes' difference ratios of one expression.
struct Appearance {
  double lower = 0, lower_geometry = 0;  // with the textures, with the geometry alone
  double eyes = 0, eyes_geometry = 0;
};

// The appearance ratios per expression, with and without the textures.
std::map<std::string, Appearance> appearance(const std::string& set) {
  const shape::Scheme scheme = shape::find_scheme("ibug68-extended");
  const auto samples = load_expression_sets({set}, SetLayout::kAuto, scheme, "", 0);
  std::vector<LabelledShape> shapes;
  std::vector<std::string> images;
  for (const auto& s : samples) {
    if (!s.shape) continue;
    shapes.push_back({s.sample.subject, s.sample.expression, *s.shape});
    images.push_back(s.sample.image);
  }
  std::map<std::string, Appearance> out;
  for (TextureMode mode : {TextureMode::kAll, TextureMode::kNone}) {
    WarpEvaluationOptions o;
    o.texture = mode;
    const auto scored = evaluate_warps(scheme, shapes, images, nullptr, o);
    for (const auto& m : summarise_warps(scored, {"mouth"})) {
      EXPECT_EQ(m.scored, m.cases) << m.expression;
      const double lower = m.lower_mad / m.lower_mad_baseline;
      const double eyes = m.eyes_mad / m.eyes_mad_baseline;
      Appearance& a = out[m.expression];
      (mode == TextureMode::kAll ? a.lower : a.lower_geometry) = lower;
      (mode == TextureMode::kAll ? a.eyes : a.eyes_geometry) = eyes;
    }
  }
  return out;
}

}  // namespace

TEST(TextureData, LondonHappyLooksMoreLikeTheRealSmile) {
  const std::string root = test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset";
  const auto a = appearance(root + "/london");
  const Appearance& happy = a.at("happy");
  EXPECT_LT(happy.lower, happy.lower_geometry);
  EXPECT_LT(happy.lower, 0.92);  // measured 0.884 (geometry alone 0.930), 2026-12-17
}

TEST(TextureData, YaleExpressionsLookMoreLikeTheRealOnes) {
  const std::string root = test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset";
  const auto a = appearance(yale_manifest(root));
  for (const char* e : {"happy", "surprised"}) {
    EXPECT_LT(a.at(e).lower, a.at(e).lower_geometry) << e;
  }
  for (const char* e : {"happy", "sad", "surprised"}) EXPECT_LT(a.at(e).lower, 1.0) << e;
  // The eyes: sleepiness and surprise are where they act (measured 0.818 and 0.870, geometry
  // alone 0.865 and 0.871, 2026-12-18: the surprise's textures barely help its eyes since the
  // ratio image fades where Yale's photos end above the forehead).
  for (const char* e : {"sleepy", "surprised"}) {
    EXPECT_LT(a.at(e).eyes, a.at(e).eyes_geometry) << e;
    EXPECT_LT(a.at(e).eyes, 0.9) << e;
  }
}
