#include <gtest/gtest.h>

#include <fstream>

#include "mien/core/error.hpp"
#include "mien/shape/scheme.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

TEST(Scheme, ShippedSchemesAreConsistent) {
  for (const std::string name : {"ibug68", "xm2vts68"}) {
    const Scheme s = find_scheme(name);
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(s.n_points, 68);
    for (int i = 0; i < 68; ++i) EXPECT_EQ(s.mirror[s.mirror[i]], i);
    EXPECT_EQ(s.fapu.size(), 5u);
    EXPECT_EQ(s.fap_groups.size(), 5u);
  }
  const Scheme ibug = find_scheme("ibug68");
  EXPECT_EQ(ibug.outer_eye_corners, (std::vector<int>{36, 45}));
  EXPECT_EQ(ibug.mirror[36], 45);
  EXPECT_EQ(ibug.mirror[8], 8);
  EXPECT_EQ(ibug.fapu_named("MWO").to, std::vector<int>{54});
}

TEST(Scheme, BrokenFilesNameTheProblem) {
  const std::string dir = mien::test::temp_dir("scheme");
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    const std::string path = dir + "/s.yml";
    std::ofstream(path) << "%YAML:1.0\n---\n" << text;
    try {
      load_scheme(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const mien::FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("format: mien.asm_model\nformat_version: 1\n", "expected 'mien.scheme'");
  expect_error("format: mien.scheme\nformat_version: 9\nscheme: {}\n", "newer");
  expect_error(
      "format: mien.scheme\nformat_version: 1\nscheme: { name: x, n_points: 3, mirror: [1, 0] }\n",
      "mirror has 2 entries");
  expect_error(
      "format: mien.scheme\nformat_version: 1\nscheme: { name: x, n_points: 3, mirror: [1, 2, 0] "
      "}\n",
      "not symmetric");
  EXPECT_THROW(find_scheme("no_such_scheme"), mien::InvalidArgument);
}
