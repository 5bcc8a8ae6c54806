#include "engine/spatial/angle_set.h"

#include <gtest/gtest.h>

#include <random>

#include "engine/common/units.h"
#include "engine/spatial/interval.h"

namespace lama::spatial {
namespace {

TEST(IntervalTest, SetOperationsAreRegularized) {
  const IntervalSet a(Interval(0, 3));
  const IntervalSet b(Interval(1, 2));
  const IntervalSet diff = a.Subtract(b);
  ASSERT_EQ(diff.intervals().size(), 2u);
  EXPECT_EQ(diff.intervals()[0], Interval(0, 1));
  EXPECT_EQ(diff.intervals()[1], Interval(2, 3));
  // Intervals that only touch share no length.
  EXPECT_TRUE(IntervalSet(Interval(0, 1)).Intersect(IntervalSet(Interval(1, 2))).IsEmpty());
  // A point (a fixed coordinate) is kept where it lies inside.
  EXPECT_EQ(IntervalSet(Interval::Point(1.5)).Intersect(a).intervals()[0], Interval::Point(1.5));
  // Subtracting a point removes nothing.
  EXPECT_DOUBLE_EQ(a.Subtract(IntervalSet(Interval::Point(1))).Measure(), 3.0);
  EXPECT_DOUBLE_EQ(a.Union(IntervalSet(Interval(2.5, 4))).Measure(), 4.0);
  EXPECT_EQ(b.Complement({0, 3}).Measure(), 2.0);
}

TEST(IntervalTest, RandomSetsObeyTheLawsPointwise) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 10);
  auto random_set = [&] {
    std::vector<Interval> v;
    for (int i = 0; i < 4; ++i) {
      const double a = u(rng);
      v.push_back({a, a + u(rng) / 3});
    }
    return IntervalSet(v);
  };
  for (int trial = 0; trial < 200; ++trial) {
    const IntervalSet a = random_set(), b = random_set(), c = random_set();
    for (int s = 0; s < 50; ++s) {
      const double x = u(rng);
      const bool in_a = a.Contains(x), in_b = b.Contains(x), in_c = c.Contains(x);
      EXPECT_EQ(a.Union(b).Contains(x), in_a || in_b);
      EXPECT_EQ(a.Intersect(b.Union(c)).Contains(x), in_a && (in_b || in_c));
      // Off boundaries (probability 1), the difference is the set difference.
      EXPECT_EQ(a.Subtract(b).Contains(x), in_a && !in_b);
    }
    EXPECT_NEAR(a.Union(b).Measure(), a.Measure() + b.Measure() - a.Intersect(b).Measure(), 1e-9);
  }
}

TEST(AngleSetTest, ArcsWrapAroundZero) {
  const AngleSet arc = AngleSet::Arc(Degrees(350), Degrees(20));
  EXPECT_TRUE(arc.Contains(Degrees(355)));
  EXPECT_TRUE(arc.Contains(Degrees(5)));
  EXPECT_FALSE(arc.Contains(Degrees(20)));
  const std::vector<AngleInterval> arcs = arc.Arcs();
  ASSERT_EQ(arcs.size(), 1u);
  EXPECT_NEAR(arcs[0].width, Degrees(20), 1e-12);
  EXPECT_NEAR(arc.Complement().Measure(), Degrees(340), 1e-12);
  EXPECT_TRUE(arc.Union(arc.Complement()).IsFull());
  EXPECT_NEAR(arc.Shifted(Degrees(20)).Arcs()[0].start, Degrees(10), 1e-12);
}

TEST(AngleSetTest, HalfTurnSymmetryOfTheHand) {
  // IV.4.2: a hand at theta and at theta + pi is the same grasp, so an obstacle blocking
  // [200, 220] degrees blocks [20, 40] degrees of the half circle.
  const AngleSet blocked =
      AngleSet::Arc(Degrees(200), Degrees(20)).Union(AngleSet::Arc(Degrees(90), Degrees(10)));
  const AngleSet folded = blocked.ModHalfTurn();
  EXPECT_DOUBLE_EQ(folded.period(), kPi);
  EXPECT_TRUE(folded.Contains(Degrees(30)));
  EXPECT_TRUE(folded.Contains(Degrees(95)));
  EXPECT_FALSE(folded.Contains(Degrees(60)));
  EXPECT_NEAR(folded.Measure(), Degrees(30), 1e-12);
  // A blocked arc across pi folds onto both ends of the half circle.
  const AngleSet across = AngleSet::Arc(Degrees(170), Degrees(20)).ModHalfTurn();
  EXPECT_TRUE(across.Contains(Degrees(175)));
  EXPECT_TRUE(across.Contains(Degrees(5)));
  EXPECT_NEAR(across.Measure(), Degrees(20), 1e-12);
}

TEST(AngleSetTest, SinglePointsAreFixedOrientations) {
  EXPECT_NEAR(*AngleSet::Point(Degrees(30)).SinglePoint(), Degrees(30), 1e-12);
  EXPECT_FALSE(AngleSet::Arc(0, 0.1).SinglePoint());
  EXPECT_TRUE(AngleSet::Point(0).Intersect(AngleSet::Arc(Degrees(-5), Degrees(10))).SinglePoint());
}

}  // namespace
}  // namespace lama::spatial
