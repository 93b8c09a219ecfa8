// The mesh and the piecewise-affine warp (eq 9-11), fold-overs, the opened mouth, image metrics.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <random>

#include "mien/fap/image_similarity.hpp"
#include "mien/fap/mesh.hpp"
#include "mien/fap/mouth.hpp"
#include "mien/fap/synthesis.hpp"
#include "mien/fap/warp.hpp"
#include "synthetic.hpp"

using namespace mien;
using namespace mien::fap;

namespace {

// A textured test image: smooth colour ramps plus a checkerboard, so that any misplaced pixel
// shows.
cv::Mat test_image(cv::Size size) {
  cv::Mat m(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const int check = ((x / 7 + y / 7) % 2) * 60;
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(uchar(x % 256), uchar((y * 2) % 256), uchar(check + 100));
    }
  return m;
}

// Pale skin with the outer lips of `face` (points 48-59) filled red.
cv::Mat red_lips_photo(const shape::Shape& face) {
  cv::Mat img(400, 400, CV_8UC3, cv::Scalar(170, 190, 230));
  std::vector<cv::Point> lips;
  for (int i = 48; i < 60; ++i) lips.emplace_back(int(face.x(i)), int(face.y(i)));
  cv::fillConvexPoly(img, lips, cv::Scalar(60, 60, 180));
  return img;
}

}  // namespace

TEST(Mesh, CoversTheImageWithPositiveTriangles) {
  const shape::Shape face = test::face68();
  const Mesh mesh = build_mesh(face, {400, 400});
  EXPECT_EQ(mesh.n_landmarks, 68);
  EXPECT_EQ(mesh.vertices.size(), 68u + 16u);
  double area = 0;
  for (const auto& t : mesh.triangles) {
    const double a = signed_area2(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
    EXPECT_GT(a, 0);
    area += a / 2;
  }
  // The triangles tile the image rectangle exactly (0..399 on both axes).
  EXPECT_NEAR(area, 399.0 * 399.0, 1e-6);
  // Every landmark is a vertex of some triangle.
  std::vector<int> used(mesh.vertices.size(), 0);
  for (const auto& t : mesh.triangles)
    for (int v : t) used[v] = 1;
  for (int i = 0; i < 68; ++i) EXPECT_TRUE(used[i]) << i;
}

TEST(Warp, AffinesMapEveryTriangleVertexExactly) {
  const shape::Shape face = test::face68();
  const Mesh mesh = build_mesh(face, {400, 400});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  shape::Shape moved = face;
  for (int i = 0; i < 68; ++i) moved.set(i, face.x(i) + d(rng), face.y(i) + d(rng));
  const auto to = moved_vertices(mesh, moved);
  const auto a = triangle_affines(mesh, mesh.vertices, to);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int v : mesh.triangles[t]) {
      const cv::Vec3d p(to[v].x, to[v].y, 1.0);
      const cv::Vec2d q = a[t] * p;
      EXPECT_NEAR(q[0], mesh.vertices[v].x, 1e-9);
      EXPECT_NEAR(q[1], mesh.vertices[v].y, 1e-9);
    }
  }
}

TEST(Warp, UnmovedTrianglesAreTheIdentity) {
  const cv::Mat img = test_image({400, 400});
  const shape::Shape face = test::face68();
  const Mesh mesh = build_mesh(face, img.size());
  // Nothing moves: the output is the input, bit for bit.
  const WarpResult same = warp_piecewise_affine(img, mesh, mesh.vertices);
  EXPECT_EQ(same.moved_triangles, 0);
  EXPECT_EQ(cv::norm(same.image, img, cv::NORM_INF), 0.0);
  // One mouth corner moves: pixels outside the triangles around it stay bit for bit.
  shape::Shape moved = face;
  moved.set(48, face.x(48) - 3, face.y(48) - 2);
  const auto to = moved_vertices(mesh, moved);
  const WarpResult r = warp_piecewise_affine(img, mesh, to);
  EXPECT_GT(r.moved_triangles, 0);
  cv::Mat touched(img.size(), CV_8U, cv::Scalar(0));
  for (const auto& t : mesh.triangles) {
    if (t[0] != 48 && t[1] != 48 && t[2] != 48) continue;
    std::vector<cv::Point> poly;
    for (int v : t) poly.emplace_back(int(std::lround(to[v].x)), int(std::lround(to[v].y)));
    for (int v : t)
      poly.emplace_back(int(std::lround(mesh.vertices[v].x)), int(std::lround(mesh.vertices[v].y)));
    std::vector<cv::Point> hull;
    cv::convexHull(poly, hull);
    cv::fillConvexPoly(touched, hull, cv::Scalar(255));
  }
  cv::dilate(touched, touched, cv::Mat(), {-1, -1}, 2);
  cv::Mat diff;
  cv::absdiff(r.image, img, diff);
  diff.setTo(cv::Scalar::all(0), touched);
  EXPECT_EQ(cv::norm(diff, cv::NORM_INF), 0.0);
}

TEST(Warp, MovedTriangleCarriesItsTexture) {
  // A pure translation of every landmark by (3, 2): inside the face, where every triangle moves
  // rigidly, output(p) = input(p - (3, 2)) up to bilinear rounding.
  const cv::Mat img = test_image({400, 400});
  const shape::Shape face = test::face68();
  const Mesh mesh = build_mesh(face, img.size());
  shape::Shape moved = face;
  for (int i = 0; i < 68; ++i) moved.set(i, face.x(i) + 3, face.y(i) + 2);
  const WarpResult r = warp_piecewise_affine(img, mesh, moved_vertices(mesh, moved));
  for (const cv::Point p : {cv::Point(200, 180), cv::Point(170, 230), cv::Point(230, 200)}) {
    const cv::Vec3b got = r.image.at<cv::Vec3b>(p);
    const cv::Vec3b want = img.at<cv::Vec3b>(p - cv::Point(3, 2));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1) << p;
  }
}

TEST(Mesh, FoldOverIsCaughtAndLimited) {
  const shape::Shape face = test::face68();
  const Mesh mesh = build_mesh(face, {400, 400});
  // Drag the nose tip far below the chin: triangles turn over.
  shape::Shape folded = face;
  folded.set(30, face.x(30), face.y(30) + 120);
  const auto to = moved_vertices(mesh, folded);
  EXPECT_FALSE(folded_triangles(mesh, to).empty());
  const double t = largest_unfolded_step(mesh, to);
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 1.0);
  std::vector<cv::Point2d> partial(to.size());
  for (size_t i = 0; i < to.size(); ++i)
    partial[i] = mesh.vertices[i] + t * (to[i] - mesh.vertices[i]);
  EXPECT_TRUE(folded_triangles(mesh, partial).empty());
  const WarpResult w =
      warp_piecewise_affine(cv::Mat(400, 400, CV_8UC3, cv::Scalar::all(9)), mesh, to);
  EXPECT_FALSE(w.folded.empty());
  // The synthesis shortens the move until nothing folds.
  const Synthesis s = synthesise_expression(test_image({400, 400}), test::ibug68(), face, folded);
  EXPECT_GT(s.folded, 0);
  EXPECT_LT(s.step, 1.0);
  EXPECT_TRUE(folded_triangles(s.mesh, moved_vertices(s.mesh, s.shape)).empty());
}

// A neutral triangle under 2 px thick (closed lips' corners meet in such slivers, the order of
// their points noise at 1 px of landmark error) holds no texture to mirror: its flip is no fold.
TEST(Mesh, ASliverUnderTwoPixelsThickDoesNotFold) {
  for (const double height : {1.5, 3.0}) {
    Mesh mesh;
    mesh.n_landmarks = 3;
    mesh.vertices = {{0, 0}, {40, 0}, {20, height}};
    mesh.triangles = {{0, 1, 2}};
    const std::vector<cv::Point2d> flipped = {{0, 0}, {40, 0}, {20, -10}};
    EXPECT_EQ(folded_triangles(mesh, flipped).empty(), height < 2.0) << height;
  }
}

TEST(Mouth, OpenedMouthIsShadedNotStretched) {
  // Pale skin with red lips, the mouth closed: the inner lips meet on y = 240.
  shape::Shape face = test::face68();
  for (int i : {61, 62, 63, 65, 66, 67}) face.set(i, face.x(i), 240);
  cv::Mat img = red_lips_photo(face);
  shape::Shape open = face;
  for (int i : {61, 62, 63}) open.set(i, face.x(i), face.y(i) - 4);   // upper inner lip up
  for (int i : {65, 66, 67}) open.set(i, face.x(i), face.y(i) + 10);  // lower inner lip down
  for (int i : {55, 56, 57, 58, 59}) open.set(i, face.x(i), face.y(i) + 10);
  SynthesisOptions plain;
  plain.fill_mouth = false;
  const Synthesis stretched = synthesise_expression(img, test::ibug68(), face, open, plain);
  const Synthesis shaded = synthesise_expression(img, test::ibug68(), face, open);
  EXPECT_TRUE(shaded.mouth.applied);
  EXPECT_TRUE(shaded.mouth.cavity);
  EXPECT_GT(shaded.mouth.shaded_pixels, 100);
  const cv::Point centre(200, 244);  // inside the opened mouth
  const cv::Vec3b lip = stretched.image.at<cv::Vec3b>(centre);
  const cv::Vec3b cavity = shaded.image.at<cv::Vec3b>(centre);
  EXPECT_GT(lip[2], 150);    // without shading: the stretched red lip
  EXPECT_LT(cavity[2], 70);  // with it: a dark cavity
  // Outside the mouth the two agree.
  EXPECT_EQ(cv::norm(stretched.image(cv::Rect(0, 0, 400, 150)),
                     shaded.image(cv::Rect(0, 0, 400, 150)), cv::NORM_INF),
            0.0);
}

TEST(ImageSimilarity, IdenticalNoisyAndMasked) {
  const cv::Mat a = test_image({120, 100});
  cv::Mat mask(a.size(), CV_8U, cv::Scalar(0));
  cv::rectangle(mask, cv::Rect(20, 20, 60, 50), cv::Scalar(255), cv::FILLED);
  EXPECT_NEAR(masked_ssim(a, a, mask), 1.0, 1e-6);  // single-precision filtering
  EXPECT_TRUE(std::isinf(masked_psnr(a, a, mask)));
  cv::Mat noisy, noise(a.size(), CV_32FC3), b;
  a.convertTo(noisy, CV_32FC3);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(20));
  noisy += noise;
  noisy.convertTo(b, CV_8UC3);
  EXPECT_LT(masked_ssim(a, b, mask), 0.99);
  EXPECT_LT(masked_psnr(a, b, mask), 40.0);
  // Damage outside the mask does not count.
  cv::Mat c = a.clone();
  c(cv::Rect(0, 0, 10, 10)).setTo(cv::Scalar::all(0));
  EXPECT_TRUE(std::isinf(masked_psnr(a, c, mask)));
}

TEST(Mouth, CrossedInnerLipsAreMadeToMeet) {
  const shape::Shape face = test::face68();
  // Unchanged when the lips do not cross.
  EXPECT_EQ(
      (uncross_inner_lips(test::ibug68(), face).points() - face.points()).cwiseAbs().maxCoeff(),
      0.0);
  // The upper inner lip 3 px below the lower one (as fitted closed mouths often are).
  shape::Shape crossed = face;
  for (int i : {61, 62, 63}) crossed.set(i, face.x(i), 243);
  for (int i : {65, 66, 67}) crossed.set(i, face.x(i), 240);
  const shape::Shape fixed = uncross_inner_lips(test::ibug68(), crossed);
  for (auto [up, low] : {std::pair{61, 67}, {62, 66}, {63, 65}}) {
    EXPECT_LE(fixed.y(up), fixed.y(low) + 1e-9) << up;
    EXPECT_NEAR(fixed.y(up), 241.5, 0.6) << up;  // they meet in the middle
    EXPECT_NEAR(fixed.x(up), face.x(up), 1e-9);
  }
  for (int i = 0; i < 60; ++i) EXPECT_EQ(fixed.point(i), crossed.point(i));
}

// A smiling mouth whose inner corners are raised to the outer upper lip's height (a HELEN child,
// her face rolled): the outer upper lip lies on average below the inner corners' line, which made
// the lips read the wrong way round, and the crossed inner lips stayed crossed (every opening move
// then folded the lip triangles and the whole face was held back to 0.6 of its move).
TEST(Mouth, CrossedInnerLipsMeetWhenTheOuterUpperLipDipsBelowTheCorners) {
  shape::Shape face = test::face68();
  for (int i : {60, 64}) face.set(i, face.x(i), 232);
  for (int i : {49, 50, 51, 52, 53}) face.set(i, face.x(i), 234);
  for (int i : {61, 62, 63}) face.set(i, face.x(i), 240);
  for (int i : {65, 66, 67}) face.set(i, face.x(i), 237);
  const shape::Shape fixed = uncross_inner_lips(test::ibug68(), face);
  for (auto [up, low] : {std::pair{61, 67}, {62, 66}, {63, 65}}) {
    EXPECT_LE(fixed.y(up), fixed.y(low) + 1e-9) << up;
    EXPECT_NEAR(fixed.y(up), 238.5, 0.6) << up;
  }
}

TEST(Mouth, NarrowedInnerLipsKeepTheirShareOfTheAreaAndTheirCorners) {
  shape::Shape face = test::face68();
  for (int i : {61, 62, 63}) face.set(i, face.x(i), 236);
  for (int i : {65, 66, 67}) face.set(i, face.x(i), 248);
  const auto area = [](const shape::Shape& s) {
    std::vector<cv::Point2f> p;
    for (int i = 60; i < 68; ++i) p.emplace_back(float(s.x(i)), float(s.y(i)));
    return std::abs(cv::contourArea(p));
  };
  for (double keep : {0.0, 0.25, 0.6, 1.0}) {
    const shape::Shape n = narrow_inner_lips(test::ibug68(), face, keep);
    EXPECT_NEAR(area(n), keep * area(face), 0.02 * area(face)) << keep;
    EXPECT_EQ(n.point(60), face.point(60));
    EXPECT_EQ(n.point(64), face.point(64));
    for (int i = 0; i < 60; ++i) EXPECT_EQ(n.point(i), face.point(i));
  }
}

// Red lips closed on y = 242, but the inner-lip points placed 5 px apart over the lips (as the
// ASM places them on closed mouths: they enclose about 0.23 of the outer lips' area, under the
// 0.3 at which lips count as apart whatever lies between them): `grow` px more between them in
// the expression.
Synthesis apart_lips_opened_by(double grow, cv::Mat& img) {
  shape::Shape face = test::face68();
  img = red_lips_photo(face);
  for (int i : {61, 62, 63}) face.set(i, face.x(i), 240);
  for (int i : {65, 66, 67}) face.set(i, face.x(i), 245);
  shape::Shape expressed = face;
  for (int i : {65, 66, 67, 55, 56, 57, 58, 59}) expressed.set(i, face.x(i), face.y(i) + grow);
  return synthesise_expression(img, test::ibug68(), face, expressed);
}

TEST(Mouth, LipsPlacedApartOnAClosedMouthOpenOnlyByTheirGrowth) {
  cv::Mat img;
  // Barely more apart: the lips still meet, nothing is shaded (it was a dark slit as wide as the
  // whole inner-lip polygon).
  const Synthesis slight = apart_lips_opened_by(0.5, img);
  EXPECT_FALSE(slight.mouth.applied);
  EXPECT_EQ(slight.mouth.shaded_pixels, 0);
  // 12 px more: the opening is the growth, about 12 / 17 of the polygon, in its middle.
  const Synthesis wide = apart_lips_opened_by(12, img);
  ASSERT_TRUE(wide.mouth.applied);
  EXPECT_NEAR(wide.mouth.opening_area / wide.mouth.expression_area, 12.0 / 17.0, 0.05);
  EXPECT_NEAR(wide.mouth.opening_area, wide.mouth.expression_area - wide.mouth.neutral_area,
              1e-6 + 0.05 * wide.mouth.expression_area);
  EXPECT_LT(wide.image.at<cv::Vec3b>(249, 200)[2], 70);  // the middle of the opening is dark
  // Its top and bottom rows stay lip: the upper inner lip is at 240 px, the opening's top near
  // 240 + 0.15 * 17, the lower inner lip at 257, the opening's bottom near 257 - 0.15 * 17 (the
  // rows between are the feathered edge).
  EXPECT_GT(wide.image.at<cv::Vec3b>(240, 200)[2], 150);
  EXPECT_GT(wide.image.at<cv::Vec3b>(257, 200)[2], 150);
}

TEST(Mouth, ANeutralMouthShowingTeethKeepsItsTexture) {
  // Red lips around white teeth, but the inner-lip points placed together (as the ASM does on
  // smiling photos): the mouth is open already, its warped teeth stay unshaded.
  shape::Shape face = test::face68();
  cv::Mat img = red_lips_photo(face);
  cv::rectangle(img, cv::Rect(182, 236, 36, 9), cv::Scalar(235, 240, 240), cv::FILLED);
  for (int i : {61, 62, 63, 65, 66, 67}) face.set(i, face.x(i), 240);
  shape::Shape open = face;
  for (int i : {61, 62, 63}) open.set(i, face.x(i), face.y(i) - 4);
  for (int i : {65, 66, 67}) open.set(i, face.x(i), face.y(i) + 10);
  const Synthesis s = synthesise_expression(img, test::ibug68(), face, open);
  EXPECT_FALSE(s.mouth.applied);
  EXPECT_GE(s.mouth.teeth_fraction, 0.12);
}

// The test face with its inner lips apart (the upper at `upper`, the lower at `lower` px), the
// opening between them painted `inside` over red lips, and the same face with the jaw dropped by
// `drop` px (the lower lip, inner and outer, moved down).
struct PartedMouth {
  shape::Shape face, open;
  cv::Mat photo;
};

PartedMouth parted_mouth(double upper, double lower, cv::Scalar inside, double drop) {
  PartedMouth m;
  m.face = test::face68();
  m.photo = red_lips_photo(m.face);
  for (int i : {61, 62, 63}) m.face.set(i, m.face.x(i), upper);
  for (int i : {65, 66, 67}) m.face.set(i, m.face.x(i), lower);
  std::vector<cv::Point> opening;
  for (int i = 60; i < 68; ++i) opening.emplace_back(int(m.face.x(i)), int(m.face.y(i)));
  cv::fillConvexPoly(m.photo, opening, inside);
  m.open = m.face;
  for (int i : {65, 66, 67, 55, 56, 57, 58, 59}) m.open.set(i, m.face.x(i), m.face.y(i) + drop);
  return m;
}

TEST(Mouth, TeethBetweenLipsPlacedApartStayWithTheUpperLipAndTheCavityOpensBelow) {
  // Red lips parted over white teeth: the inner lips 8 px apart (y 236 and 244), as the
  // astronaut's.
  // The jaw drops: the lower lip 12 px down.
  const PartedMouth m = parted_mouth(236, 244, cv::Scalar(235, 240, 240), 12);
  const Synthesis s = synthesise_expression(m.photo, test::ibug68(), m.face, m.open);
  ASSERT_TRUE(s.mouth.applied);
  EXPECT_TRUE(s.mouth.own_teeth);
  EXPECT_FALSE(s.mouth.learned);
  // The teeth keep their height under the upper lip (the plain warp stretched them down to 256):
  // white at 2 and 6 px below it, the dark cavity from the old teeth's edge (244) down to the lip.
  EXPECT_GT(s.image.at<cv::Vec3b>(238, 200)[0], 200);
  EXPECT_GT(s.image.at<cv::Vec3b>(242, 200)[0], 200);
  EXPECT_LT(s.image.at<cv::Vec3b>(250, 200)[2], 70);
  EXPECT_LT(s.image.at<cv::Vec3b>(250, 200)[0], 70);
  // Darkest in the teeth's shadow, lighter and in the lips' red towards the lower lip (a flat
  // black wedge there read as pasted on): under the teeth at 246, near the lower lip (256) at 253.
  const cv::Vec3b shadow = s.image.at<cv::Vec3b>(246, 200), deep = s.image.at<cv::Vec3b>(253, 200);
  EXPECT_GT(int(deep[2]), int(shadow[2]) + 20);
  EXPECT_GT(int(deep[2]), int(deep[0]) + 20);
  // Outside the inner lips nothing changed but the lips' own move: the upper half of the
  // picture is the plain warp's.
  SynthesisOptions plain;
  plain.fill_mouth = false;
  const Synthesis warped = synthesise_expression(m.photo, test::ibug68(), m.face, m.open, plain);
  EXPECT_EQ(cv::norm(warped.image(cv::Rect(0, 0, 400, 230)), s.image(cv::Rect(0, 0, 400, 230)),
                     cv::NORM_INF),
            0.0);
  EXPECT_GT(warped.image.at<cv::Vec3b>(250, 200)[0], 200);  // the plain warp's stretched teeth
  // The cavity follows the lower lip's curve, at most 3 px beyond the inner-lip polygon, feathered
  // over a few more: farther than 6 px from it every pixel is the plain warp's.
  std::vector<cv::Point> inner;
  for (int i = 60; i < 68; ++i) inner.emplace_back(int(m.open.x(i)), int(m.open.y(i)));
  cv::Mat near(s.image.size(), CV_8U, cv::Scalar(0));
  cv::fillPoly(near, std::vector<std::vector<cv::Point>>{inner}, cv::Scalar(255));
  cv::dilate(near, near, cv::getStructuringElement(cv::MORPH_ELLIPSE, {13, 13}));
  cv::Mat changed;
  cv::absdiff(warped.image, s.image, changed);
  cv::cvtColor(changed, changed, cv::COLOR_BGR2GRAY);
  changed.setTo(0, near);
  EXPECT_EQ(cv::countNonZero(changed), 0);
}

// A mouth open wide on a tongue of nearly the lips' colour (no teeth): inner lips 12 px apart,
// 0.6 of the outer lips' area, so open whatever the colour inside.
Synthesis tongue_mouth_dropped_by(double drop, SynthesisOptions options = {}) {
  // The tongue 23 from the lips' (60, 60, 180).
  const PartedMouth m = parted_mouth(235, 247, cv::Scalar(75, 75, 190), drop);
  return synthesise_expression(m.photo, test::ibug68(), m.face, m.open, options);
}

TEST(Mouth, AMouthOpenWideKeepsItsOwnInterior) {
  SynthesisOptions plain;
  plain.fill_mouth = false;
  // Opened by a quarter: the warp's stretch of its own interior, nothing shaded (the narrowed
  // growth of a closed mouth was shaded before, a dark band across the tongue).
  const Synthesis little = tongue_mouth_dropped_by(3);
  EXPECT_TRUE(little.mouth.own_interior);
  EXPECT_FALSE(little.mouth.applied);
  EXPECT_EQ(cv::norm(little.image, tongue_mouth_dropped_by(3, plain).image, cv::NORM_INF), 0);
  // Opened to twice its height: the tongue stays under the upper lip at its own height (it filled
  // 235-247; the plain warp stretches it to 259), the cavity opens below it.
  const Synthesis wide = tongue_mouth_dropped_by(12);
  ASSERT_TRUE(wide.mouth.applied);
  EXPECT_TRUE(wide.mouth.own_interior);
  EXPECT_FALSE(wide.mouth.own_teeth);
  const cv::Vec3b tongue = wide.image.at<cv::Vec3b>(239, 200),
                  cavity = wide.image.at<cv::Vec3b>(252, 200);
  EXPECT_GT(tongue[2], 170);
  EXPECT_GT(tongue[0], 65);
  EXPECT_LT(cavity[2], 70);
  EXPECT_GT(tongue_mouth_dropped_by(12, plain).image.at<cv::Vec3b>(252, 200)[2], 170);
}

// Warm-lit teeth between lips 6 px apart: yellow (too saturated for the teeth test) but for a
// strip of grey-white ones, so the test finds some teeth and not enough. The jaw drops 12 px, the
// opening grows 3 times: the teeth stay under the upper lip, the cavity opens below them (the
// plain warp stretches them to the lower lip; the learned surprise covered them).
TEST(Mouth, WarmLitTeethTheTestMostlyMissesStayUnderTheUpperLip) {
  PartedMouth m = parted_mouth(237, 243, cv::Scalar(150, 215, 235), 12);
  cv::rectangle(m.photo, cv::Rect(196, 238, 5, 4), cv::Scalar(235, 240, 240), cv::FILLED);
  const Synthesis s = synthesise_expression(m.photo, test::ibug68(), m.face, m.open);
  EXPECT_GT(s.mouth.teeth_fraction, 0.02);
  EXPECT_LT(s.mouth.teeth_fraction, 0.2);
  ASSERT_TRUE(s.mouth.applied);
  EXPECT_TRUE(s.mouth.own_interior);
  const cv::Vec3b teeth = s.image.at<cv::Vec3b>(239, 185), cavity = s.image.at<cv::Vec3b>(250, 185);
  EXPECT_GT(teeth[1], 190);
  EXPECT_LT(cavity[1], 70);
}

// Warm-lit teeth with dark gaps between lips 8 px apart (0.37 of the outer lips' area): too
// saturated for the teeth test, and their mean colour is within the lip colour's distance (as a
// HELEN girl's, 103770709_1). Apart by that share and lighter than the lips in a quarter of the
// opening, the mouth is open and keeps its own interior: a sad face's small growth leaves the
// warp as it is (a dark slit was cut across the teeth), a dropped jaw keeps the teeth under the
// upper lip. The same opening dark throughout (a seam between parted lips) is not kept.
PartedMouth gap_toothed_mouth(double drop, cv::Scalar teeth, cv::Scalar gaps) {
  PartedMouth m = parted_mouth(236, 244, teeth, drop);
  for (int y = 0; y < m.photo.rows; ++y)
    for (int x = 0; x < m.photo.cols; ++x) {
      cv::Vec3b& px = m.photo.at<cv::Vec3b>(y, x);
      if ((x / 3) % 2 == 1 && px == cv::Vec3b(uchar(teeth[0]), uchar(teeth[1]), uchar(teeth[2])))
        px = cv::Vec3b(uchar(gaps[0]), uchar(gaps[1]), uchar(gaps[2]));
    }
  return m;
}

TEST(Mouth, WarmTeethWithGapsBetweenLipsApartKeepTheirOwnInterior) {
  const cv::Scalar teeth(100, 130, 215), gaps(30, 30, 120), seam(30, 30, 60);
  SynthesisOptions plain;
  plain.fill_mouth = false;
  const PartedMouth sad = gap_toothed_mouth(1.5, teeth, gaps);
  const Synthesis little = synthesise_expression(sad.photo, test::ibug68(), sad.face, sad.open);
  EXPECT_LT(little.mouth.teeth_fraction, 0.02);
  EXPECT_TRUE(little.mouth.own_interior);
  EXPECT_FALSE(little.mouth.applied);
  EXPECT_EQ(
      cv::norm(little.image,
               synthesise_expression(sad.photo, test::ibug68(), sad.face, sad.open, plain).image,
               cv::NORM_INF),
      0);
  const PartedMouth wide = gap_toothed_mouth(12, teeth, gaps);
  const Synthesis dropped = synthesise_expression(wide.photo, test::ibug68(), wide.face, wide.open);
  ASSERT_TRUE(dropped.mouth.applied);
  EXPECT_TRUE(dropped.mouth.own_interior);
  EXPECT_GT(dropped.image.at<cv::Vec3b>(239, 200)[1], 110);  // a tooth (x 198-200) under the lip
  EXPECT_LT(dropped.image.at<cv::Vec3b>(252, 200)[1], 60);   // the cavity below it
  const PartedMouth dark = gap_toothed_mouth(12, seam, seam);
  const Synthesis parted = synthesise_expression(dark.photo, test::ibug68(), dark.face, dark.open);
  EXPECT_FALSE(parted.mouth.own_interior);
}

TEST(Mesh, TheLocalFoldLimitHoldsBackOnlyTheFoldingNeighbourhood) {
  const shape::Shape face = test::face68();
  // The nose tip dragged below the chin (it folds), and the mouth corners widened (they do not).
  shape::Shape target = face;
  target.set(30, face.x(30), face.y(30) + 120);
  target.set(48, face.x(48) - 4, face.y(48));
  target.set(54, face.x(54) + 4, face.y(54));
  const Synthesis local =
      synthesise_expression(test_image({400, 400}), test::ibug68(), face, target);
  EXPECT_GT(local.folded, 0);
  EXPECT_LT(local.fraction[30], 1.0);
  EXPECT_EQ(local.fraction[48], 1.0);  // far from the fold: moved in full
  EXPECT_EQ(local.fraction[54], 1.0);
  EXPECT_DOUBLE_EQ(local.shape.x(48), target.x(48));
  EXPECT_TRUE(folded_triangles(local.mesh, moved_vertices(local.mesh, local.shape)).empty());
  const auto limited = limited_points(local);
  ASSERT_FALSE(limited.empty());
  EXPECT_EQ(limited.size(), size_t(std::count_if(local.fraction.begin(), local.fraction.end(),
                                                 [](double f) { return f < 1.0; })));
  // The first sessions' global rule shortens every point's move alike.
  SynthesisOptions global;
  global.fold_limit = FoldLimit::kGlobal;
  const Synthesis g =
      synthesise_expression(test_image({400, 400}), test::ibug68(), face, target, global);
  EXPECT_LT(g.fraction[48], 1.0);
  EXPECT_DOUBLE_EQ(g.fraction[48], g.fraction[30]);
  // The rest of the face at full strength: the local limit keeps more of the move in all.
  EXPECT_GT(shape::mean_point_distance(local.shape, face),
            shape::mean_point_distance(g.shape, face));
}

TEST(Mesh, LocalFractionsAreOneWhenNothingFolds) {
  const shape::Shape face = test::face68();
  const Mesh mesh = build_mesh(face, {400, 400});
  shape::Shape small = face;
  small.set(48, face.x(48) - 2, face.y(48));
  const auto f = local_move_fractions(mesh, moved_vertices(mesh, small));
  for (double v : f) EXPECT_EQ(v, 1.0);
}

// Every pixel of the moved face takes its colour through exactly one triangle's affine map: no
// pixel along a triangle edge keeps the neutral photo's colour (a seam), and a constant photo
// stays constant bit for bit.
TEST(Warp, NoSeamsAlongTriangleEdgesAndConstantStaysConstant) {
  const shape::Shape face = test::face68(200, 200);
  const Mesh mesh = build_mesh(face, {400, 400});
  shape::Shape moved = face;
  for (int i = 0; i < face.size(); ++i) moved.set(i, face.x(i) + 3.3, face.y(i) - 2.1);
  const auto to = moved_vertices(mesh, moved);
  cv::Mat ramp(400, 400, CV_8UC1);
  for (int y = 0; y < 400; ++y)
    for (int x = 0; x < 400; ++x)
      ramp.at<uchar>(y, x) = cv::saturate_cast<uchar>(0.3 * x + 0.3 * y);
  const cv::Mat out = warp_piecewise_affine(ramp, mesh, to).image;
  // Inside the face every triangle is the same translation: out(p) = ramp(p - d).
  std::vector<cv::Point> hull_pts, hull;
  for (int i = 0; i < 17; ++i) hull_pts.emplace_back(int(moved.x(i)), int(moved.y(i)));
  for (int i = 17; i < 27; ++i) hull_pts.emplace_back(int(moved.x(i)), int(moved.y(i)));
  cv::convexHull(hull_pts, hull);
  int checked = 0, seams = 0;
  for (int y = 130; y < 280; ++y)
    for (int x = 140; x < 270; ++x) {
      if (cv::pointPolygonTest(hull, cv::Point2f(float(x), float(y)), true) < 3) continue;
      ++checked;
      const double want = 0.3 * (x - 3.3) + 0.3 * (y + 2.1);
      if (std::abs(out.at<uchar>(y, x) - want) > 1.01) ++seams;
    }
  EXPECT_GT(checked, 5000);
  EXPECT_EQ(seams, 0);
  const cv::Mat flat(400, 400, CV_8UC3, cv::Scalar(37, 140, 201));
  const cv::Mat warped = warp_piecewise_affine(flat, mesh, to).image;
  EXPECT_EQ(cv::norm(warped, flat, cv::NORM_INF), 0.0);
}

// The rasterisation is watertight: on jittered faces, every pixel of the image (which the mesh
// tiles) is covered by some triangle (a pixel on a shared edge that neither triangle took was a
// dotted seam: it kept the neutral photo's colour while its neighbours moved).
TEST(Warp, EveryPixelOfTheMeshIsCovered) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-6.0, 6.0);
  int uncovered = 0;
  for (int trial = 0; trial < 20; ++trial) {
    shape::Shape face = test::face68(200.3, 199.7);
    for (int i = 0; i < face.size(); ++i)
      face.set(i, face.x(i) + jitter(rng), face.y(i) + jitter(rng));
    const Mesh mesh = build_mesh(face, {400, 400}, MeshOptions{}, &face);
    const cv::Mat ones(400, 400, CV_8U, cv::Scalar(1));
    const FrameWarp w = warp_between_frames(ones, mesh.triangles, mesh.vertices, mesh.vertices,
                                            cv::Rect(0, 0, 400, 400));
    uncovered += 400 * 400 - cv::countNonZero(w.covered);
  }
  EXPECT_EQ(uncovered, 0);
}
