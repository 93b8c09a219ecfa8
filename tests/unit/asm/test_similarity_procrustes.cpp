#include <gtest/gtest.h>

#include "mien/shape/procrustes.hpp"
#include "mien/shape/similarity.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

TEST(Similarity, AlignRecoversRandomTransforms) {
  std::mt19937 rng(7);
  const Shape base = mien::test::ellipse(20, 3, -2, 10, 6);
  for (int trial = 0; trial < 50; ++trial) {
    const Similarity t = mien::test::random_similarity(rng);
    const Similarity est = align_similarity(base, t.apply(base));
    EXPECT_NEAR(est.a, t.a, 1e-9);
    EXPECT_NEAR(est.b, t.b, 1e-9);
    EXPECT_NEAR(est.tx, t.tx, 1e-7);
    EXPECT_NEAR(est.ty, t.ty, 1e-7);
  }
}

TEST(Similarity, InverseAndCompose) {
  std::mt19937 rng(3);
  const Similarity a = mien::test::random_similarity(rng), b = mien::test::random_similarity(rng);
  const Eigen::RowVector2d p(4.0, -7.0);
  EXPECT_LT((a.inverse().apply(a.apply(p)) - p).norm(), 1e-9);
  EXPECT_LT(((a * b).apply(p) - a.apply(b.apply(p))).norm(), 1e-9);
}

TEST(Similarity, DegenerateSourceThrows) {
  Shape same(5);
  EXPECT_THROW(align_similarity(same, mien::test::ellipse(5, 0, 0, 1, 1)), mien::InvalidArgument);
}

TEST(Procrustes, AlignsTransformedCopiesOntoOneMean) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.01);
  const Shape base = mien::test::ellipse(24, 0, 0, 10, 5);
  std::vector<Shape> shapes;
  for (int i = 0; i < 40; ++i) {
    Shape s = base;
    for (int p = 0; p < s.size(); ++p) s.set(p, s.x(p) + noise(rng), s.y(p) + noise(rng));
    shapes.push_back(mien::test::random_similarity(rng).apply(s));
  }
  const ProcrustesResult r = generalised_procrustes(shapes);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.mean.points().norm(), 1.0, 1e-9);
  EXPECT_LT(r.mean.centroid().norm(), 1e-9);
  // The mean is the base shape up to a similarity; every aligned copy lies on it.
  const Shape base_n = normalise_shape(base);
  const Shape mean_on_base = align_similarity(r.mean, base_n).apply(r.mean);
  EXPECT_LT((mean_on_base.points() - base_n.points()).norm(), 5e-3);
  for (const Shape& a : r.aligned) EXPECT_LT((a.points() - r.mean.points()).norm(), 5e-3);
}
