// Seeded property tests of the box-set algebra (issue #5, "box-set algebra laws").

#include "engine/spatial/box_set.h"

#include <gtest/gtest.h>

#include <random>

namespace lama::spatial {
namespace {

class BoxSetLaws : public ::testing::Test {
 protected:
  Box3 RandomBox() {
    Eigen::Vector3d lo(u_(rng_), u_(rng_), u_(rng_));
    Eigen::Vector3d size(s_(rng_), s_(rng_), s_(rng_));
    return {lo, lo + size};
  }
  BoxSet3 RandomSet(int n = 3) {
    std::vector<Box3> boxes;
    for (int i = 0; i < n; ++i) boxes.push_back(RandomBox());
    return BoxSet3::FromBoxes(boxes);
  }
  Eigen::Vector3d RandomPoint() { return {p_(rng_), p_(rng_), p_(rng_)}; }
  std::mt19937 rng_{2024};
  std::uniform_real_distribution<double> u_{0, 8};
  std::uniform_real_distribution<double> s_{0.5, 4};
  std::uniform_real_distribution<double> p_{-0.5, 12.5};
};

TEST_F(BoxSetLaws, MembershipMatchesTheSetOperations) {
  for (int trial = 0; trial < 60; ++trial) {
    const BoxSet3 a = RandomSet(), b = RandomSet(), c = RandomSet();
    const BoxSet3 a_or_b = a.Union(b);
    const BoxSet3 a_and_b = a.Intersect(b);
    const BoxSet3 a_minus_b = a.Subtract(b);
    const BoxSet3 distributed = a.Intersect(b.Union(c));
    const BoxSet3 distributed2 = a.Intersect(b).Union(a.Intersect(c));
    for (int s = 0; s < 200; ++s) {
      const Eigen::Vector3d p = RandomPoint();  // on a boundary with probability 0
      const bool in_a = a.Contains(p), in_b = b.Contains(p), in_c = c.Contains(p);
      EXPECT_EQ(a_or_b.Contains(p), in_a || in_b);
      EXPECT_EQ(a_and_b.Contains(p), in_a && in_b);
      EXPECT_EQ(a_minus_b.Contains(p), in_a && !in_b);
      EXPECT_EQ(distributed.Contains(p), in_a && (in_b || in_c));
      EXPECT_EQ(distributed2.Contains(p), distributed.Contains(p));
    }
  }
}

TEST_F(BoxSetLaws, VolumesObeyTheLaws) {
  const Box3 universe({-1, -1, -1}, {13, 13, 13});
  for (int trial = 0; trial < 60; ++trial) {
    const BoxSet3 a = RandomSet(), b = RandomSet(), c = RandomSet();
    const double eps = 1e-9;
    // Commutativity and associativity.
    EXPECT_NEAR(a.Union(b).Volume(), b.Union(a).Volume(), eps);
    EXPECT_NEAR(a.Intersect(b).Volume(), b.Intersect(a).Volume(), eps);
    EXPECT_NEAR(a.Union(b).Union(c).Volume(), a.Union(b.Union(c)).Volume(), eps);
    EXPECT_NEAR(a.Intersect(b).Intersect(c).Volume(), a.Intersect(b.Intersect(c)).Volume(), eps);
    // Inclusion-exclusion, idempotence, absorption.
    EXPECT_NEAR(a.Union(b).Volume(), a.Volume() + b.Volume() - a.Intersect(b).Volume(), eps);
    EXPECT_NEAR(a.Union(a).Volume(), a.Volume(), eps);
    EXPECT_NEAR(a.Intersect(a.Union(b)).Volume(), a.Volume(), eps);
    // Difference and complement: A = (A - B) + (A and B); De Morgan.
    EXPECT_NEAR(a.Subtract(b).Volume() + a.Intersect(b).Volume(), a.Volume(), eps);
    EXPECT_NEAR(a.Subtract(b).Intersect(b).Volume(), 0.0, eps);
    EXPECT_NEAR(a.Union(b).Complement(universe).Volume(),
                a.Complement(universe).Intersect(b.Complement(universe)).Volume(), eps);
    EXPECT_NEAR(a.Intersect(b).Complement(universe).Volume(),
                a.Complement(universe).Union(b.Complement(universe)).Volume(), eps);
    EXPECT_NEAR(a.Complement(universe).Complement(universe).Volume(), a.Volume(), eps);
    // The boxes of a set never overlap: their volumes add up to the set's.
    const BoxSet3 u = a.Union(b).Union(c);
    for (std::size_t i = 0; i < u.size(); ++i) {
      for (std::size_t j = i + 1; j < u.size(); ++j) {
        EXPECT_FALSE(u.boxes()[i].OverlapsInterior(u.boxes()[j]));
      }
    }
  }
}

TEST(BoxSetTest, FlatBoxesAreConstraintPlanes) {
  // A constraint plane z = 1 with a rectangular range (III.2.5, Fig 3.5).
  const BoxSet3 plane(Box3({0, 0, 1}, {4, 4, 1}));
  const BoxSet3 volume(Box3({1, 1, 0}, {2, 2, 3}));
  const BoxSet3 on_plane = plane.Intersect(volume);
  ASSERT_EQ(on_plane.size(), 1u);
  EXPECT_EQ(on_plane.boxes()[0], Box3({1, 1, 1}, {2, 2, 1}));
  // An obstacle's interior removes its part of the plane; one merely touching it removes nothing.
  EXPECT_FALSE(plane.Subtract(volume).Contains({1.5, 1.5, 1}));
  EXPECT_TRUE(plane.Subtract(volume).Contains({3, 3, 1}));
  EXPECT_TRUE(plane.Subtract(BoxSet3(Box3({1, 1, 1}, {2, 2, 3}))).Contains({1.5, 1.5, 1}));
  // Two planes at right angles meet in a line.
  const BoxSet3 other(Box3({2, -5, -5}, {2, 5, 5}));
  const BoxSet3 line = plane.Intersect(other);
  ASSERT_EQ(line.size(), 1u);
  EXPECT_EQ(line.Dimension(), 1);
  // Coplanar rectangles: union and difference within the plane.
  const BoxSet3 other_rect(Box3({2, 2, 1}, {6, 6, 1}));
  EXPECT_TRUE(plane.Union(other_rect).Contains({5, 5, 1}));
  EXPECT_FALSE(plane.Subtract(other_rect).Contains({3, 3, 1}));
  EXPECT_TRUE(plane.Subtract(other_rect).Contains({1, 3, 1}));
}

TEST(BoxSetTest, SimplifyMergesAdjacentBoxes) {
  BoxSet3 s = BoxSet3::FromBoxes({Box3({0, 0, 0}, {1, 1, 1}), Box3({1, 0, 0}, {2, 1, 1})});
  EXPECT_EQ(s.size(), 1u);
  EXPECT_NEAR(s.Volume(), 2.0, 1e-12);
}

}  // namespace
}  // namespace lama::spatial
