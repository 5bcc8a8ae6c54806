#include "engine/spatial/findspace.h"

#include <gtest/gtest.h>

#include <random>

#include "engine/common/units.h"

namespace lama::spatial {
namespace {

bool Free2(const Box2& placed, const std::vector<Box2>& obstacles) {
  for (const Box2& o : obstacles) {
    if (placed.OverlapsInterior(o)) return false;
  }
  return true;
}

bool Free3(const Box3& placed, const std::vector<Box3>& obstacles) {
  for (const Box3& o : obstacles) {
    if (placed.OverlapsInterior(o)) return false;
  }
  return true;
}

// Fig 3.7: a region with obstacles impinging on it and a 2 x 2 target area.
class Figure3_7 : public ::testing::Test {
 protected:
  Box2 region_{{0, 0}, {10, 6}};
  std::vector<Box2> obstacles_{Box2({1, 0}, {3, 2}), Box2({2, 4}, {4, 6}), Box2({5, 1}, {6, 5}),
                               Box2({7, 0}, {9, 1.5}), Box2({8, 3.5}, {10, 6})};
  Eigen::Vector2d target_{2, 2};
};

TEST_F(Figure3_7, StripsAreCutAtTheObstaclesVerticalSides) {
  // Fig 3.8.
  const FindSpace2DResult r = FindSpaceStrips2D(region_, obstacles_, target_);
  EXPECT_EQ(r.strip_edges, (std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  EXPECT_GT(r.groups, 0);
}

TEST_F(Figure3_7, GroupsAreMergedByAnOrOfTheirStrips) {
  // Figs 3.9-3.10: strips [0,1] (empty) and [1,2] (A occupies y in [0, 2]) merge into a group whose
  // free part is y in [2, 6]; the next group, [1,3], has A below and B above: y in [2, 4].
  const FindSpace2DResult r = FindSpaceStrips2D(region_, obstacles_, target_);
  auto has = [&](const Box2& b) {
    for (const Box2& a : r.areas) {
      if ((a.lo - b.lo).norm() < 1e-12 && (a.hi - b.hi).norm() < 1e-12) return true;
    }
    return false;
  };
  EXPECT_TRUE(has(Box2({0, 2}, {2, 6})));
  EXPECT_TRUE(has(Box2({1, 2}, {3, 4})));
  // Fig 3.11: the areas overlap, each is free and holds the target.
  bool overlapping = false;
  for (std::size_t i = 0; i < r.areas.size(); ++i) {
    EXPECT_TRUE(Free2(r.areas[i], obstacles_));
    EXPECT_GE(r.areas[i].Size().x(), 2.0);
    EXPECT_GE(r.areas[i].Size().y(), 2.0);
    for (std::size_t j = i + 1; j < r.areas.size(); ++j) {
      overlapping = overlapping || r.areas[i].OverlapsInterior(r.areas[j]);
    }
  }
  EXPECT_TRUE(overlapping);
}

TEST_F(Figure3_7, AreasBecomeCenterRangesInsideTheExactFreeSet) {
  const FindSpace2DResult r = FindSpaceStrips2D(region_, obstacles_, target_);
  const Box2 rel = Box2::Around(Eigen::Vector2d::Zero(), target_ / 2);
  const BoxSet2 centers = CenterRanges(r.areas, rel);
  const BoxSet2 exact = FreeCenterPositions(region_, obstacles_, {rel});
  // The area [0,2] x [2,6] holds the center on x = 1, y in [3, 5].
  EXPECT_TRUE(centers.Contains({1, 3}));
  EXPECT_TRUE(centers.Contains({1, 5}));
  EXPECT_FALSE(centers.Contains({1, 2.9}));
  for (const Box2& b : centers.boxes()) {
    EXPECT_NEAR(exact.Intersect(BoxSet2(b)).Volume(), b.Volume(), 1e-12);
    for (const Eigen::Vector2d& c : {b.lo, b.hi, b.Center()}) {
      EXPECT_TRUE(exact.Contains(c, 1e-9));
      EXPECT_TRUE(Free2(Box2::Around(c, target_ / 2).Dilated(-1e-9), obstacles_));
    }
  }
}

TEST(FindSpaceProperty, RandomScenesStripsNeverCollideAndFindWhatBruteForceFinds) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> pos(0, 10), size(0.3, 3), target(0.5, 3);
  int found_by_brute = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const Box2 region({0, 0}, {10, 8});
    std::vector<Box2> obstacles;
    const int n = 3 + trial % 25;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d lo(pos(rng), pos(rng) * 0.8);
      obstacles.push_back(Box2(lo, lo + Eigen::Vector2d(size(rng), size(rng))));
    }
    const Eigen::Vector2d t(target(rng), target(rng));
    const FindSpace2DResult r = FindSpaceStrips2D(region, obstacles, t);
    for (const Box2& a : r.areas) {
      EXPECT_TRUE(Free2(a, obstacles));
      EXPECT_TRUE(region.Contains(a));
      EXPECT_TRUE((a.Size().array() >= t.array() - 1e-12).all());
    }
    bool brute = false;
    for (double x = 0; x + t.x() <= 10 + 1e-12 && !brute; x += 0.05) {
      for (double y = 0; y + t.y() <= 8 + 1e-12 && !brute; y += 0.05) {
        brute = Free2(Box2({x, y}, {x + t.x(), y + t.y()}), obstacles);
      }
    }
    if (brute) {
      ++found_by_brute;
      EXPECT_FALSE(r.areas.empty()) << "trial " << trial;
    }
    // The exact free set is non-empty exactly when the strips find something.
    const BoxSet2 exact =
        FreeCenterPositions(region, obstacles, {Box2::Around(Eigen::Vector2d::Zero(), t / 2)});
    EXPECT_EQ(exact.IsEmpty(), r.areas.empty()) << "trial " << trial;
  }
  EXPECT_GT(found_by_brute, 30);
  EXPECT_LT(found_by_brute, 150);  // the scenes are not all easy
}

TEST(FindSpaceProperty, ThreeDimensionalStripsNeverCollideAndFindWhatBruteForceFinds) {
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> pos(0, 4), size(0.3, 2), target(0.4, 1.5);
  int found = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Box3 region({0, 0, 0}, {4, 4, 3});
    std::vector<Box3> obstacles;
    for (int i = 0; i < 4 + trial % 12; ++i) {
      const Eigen::Vector3d lo(pos(rng), pos(rng), pos(rng) * 0.75);
      obstacles.push_back(Box3(lo, lo + Eigen::Vector3d(size(rng), size(rng), size(rng))));
    }
    const Eigen::Vector3d t(target(rng), target(rng), target(rng));
    const FindSpace3DResult r = FindSpaceStrips3D(region, obstacles, t);
    for (const Box3& a : r.areas) {
      EXPECT_TRUE(Free3(a, obstacles));
      EXPECT_TRUE((a.Size().array() >= t.array() - 1e-12).all());
    }
    bool brute = false;
    for (double x = 0; x + t.x() <= 4 + 1e-12 && !brute; x += 0.1) {
      for (double y = 0; y + t.y() <= 4 + 1e-12 && !brute; y += 0.1) {
        for (double z = 0; z + t.z() <= 3 + 1e-12 && !brute; z += 0.1) {
          brute = Free3(Box3({x, y, z}, Eigen::Vector3d(x, y, z) + t), obstacles);
        }
      }
    }
    if (brute) {
      ++found;
      EXPECT_FALSE(r.areas.empty()) << trial;
    }
  }
  EXPECT_GT(found, 10);
}

TEST(FindSpaceRotations, ADiagonalSlotNeedsATurnedTarget) {
  // Fig 3.6: the target fits only when turned. Two long blocks at 45 degrees leave a diagonal slot
  // 0.6 wide; the target is 0.5 x 1.8.
  const Eigen::Vector3d along(std::cos(kPi / 4), std::sin(kPi / 4), 0);
  const Eigen::Vector3d across(-along.y(), along.x(), 0);
  std::vector<ConvexPolyhedron> obstacles;
  for (double side : {-1.0, 1.0}) {
    obstacles.push_back(ConvexPolyhedron::FromBox(
        Box3::Around(Eigen::Vector3d::Zero(), {2.0, 0.5, 0.5}),
        RigidTransform(RotationZ(kPi / 4), side * 0.8 * across + Eigen::Vector3d(0, 0, 0.5))));
  }
  const Box3 region({-1.5, -1.5, 0}, {1.5, 1.5, 1});
  const Eigen::Vector3d target(1.8, 0.5, 0.5);
  // Axis-aligned, nothing fits.
  const std::vector<RotatedPlacements> aligned =
      FindSpaceWithRotations(region, {}, obstacles, target, {0.0, kPi / 2});
  EXPECT_TRUE(aligned.empty());
  const std::vector<RotatedPlacements> turned =
      FindSpaceWithRotations(region, {}, obstacles, target);
  ASSERT_FALSE(turned.empty());
  bool at_45 = false;
  for (const RotatedPlacements& r : turned) {
    at_45 = at_45 || std::abs(r.angle - kPi / 4) < 1e-9;
    // Every range is free: the turned target at any center of it meets no obstacle.
    for (const Box3& b : r.centers_R.boxes()) {
      for (const Eigen::Vector3d& c_R : {b.lo, b.hi, b.Center()}) {
        const ConvexPolyhedron placed =
            ConvexPolyhedron::FromBox(Box3::Around(c_R, target / 2).Dilated(-1e-7), r.X_WR);
        for (const ConvexPolyhedron& o : obstacles) EXPECT_TRUE(placed.Intersect(o).IsEmpty());
      }
    }
  }
  EXPECT_TRUE(at_45);
}

}  // namespace
}  // namespace lama::spatial
