// Real faces: a neutral smile's own teeth, warm-lit and yellowish (the teeth test misses them),
// between inner lips apart by a third of the outer lips' area, are the person's interior. With
// the shipped table at mu 1, sad leaves them as warped (a black slit was cut across them; since
// 2026-12-24 its move does not open the mouth at all), and
// happy and surprised keep them under the upper lip, neither learned teeth nor the learned cavity
// laid over them (HELEN 103770709_1, a test-split photo, with its hand-placed landmarks).
#include <gtest/gtest.h>

#include "mien/core/image_io.hpp"
#include "mien/fap/fap_table_io.hpp"
#include "mien/fap/mu.hpp"
#include "mien/fap/synthesis.hpp"
#include "mien/fap/texture_apply.hpp"
#include "mien/shape/landmark_io.hpp"
#include "synthetic.hpp"

using namespace mien;
using namespace mien::fap;

TEST(MouthData, AWarmLitSmilesOwnTeethAreNeitherCutNorCovered) {
  const std::string root = test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset";
  const std::string stem = root + "/helen68/trainset/103770709_1";
  const cv::Mat photo = read_image(stem + ".jpg", cv::IMREAD_COLOR);
  const shape::Shape neutral = shape::read_pts(stem + ".pts");
  const FapTable table = load_fap_table(std::string(MIEN_SOURCE_DIR) + "/models/fap_default.yml");
  for (const std::string name : {"happy", "sad", "surprised"}) {
    const ApplyOptions mu;
    const shape::Shape target = apply_expression(table, table.find(name), neutral, mu);
    const TextureRequest texture = texture_request(table, name, mu, TextureMode::kAll);
    const Synthesis s = synthesise_expression(photo, table.scheme, neutral, target, {}, &texture);
    EXPECT_FALSE(s.mouth.learned) << name;
    if (name == "sad") {
      EXPECT_FALSE(s.mouth.applied);  // nothing shaded: the warp as it is
    }
    if (s.mouth.opening_area > 0) {  // where it opens the mouth, the opening is its own
      EXPECT_LT(s.mouth.teeth_fraction, 0.02) << name;  // the teeth test misses them
      EXPECT_TRUE(s.mouth.own_interior) << name;
    } else {
      EXPECT_EQ(name, "sad");  // the smile and the surprise open it
    }
  }
}
