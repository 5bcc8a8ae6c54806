// The bound behind sparing GJK a pin's pair with a piece it is far from
// (cylinder_face_collision.h): the gap between two convex shapes along any axis is no more than
// their distance.

#include "engine/physics/cylinder_face_collision.h"

#include <gtest/gtest.h>

#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <cmath>
#include <random>

namespace lama::physics {
namespace {

struct Closest : btDiscreteCollisionDetectorInterface::Result {
  bool found = false;
  btVector3 normal_on_b;
  double distance = 0.0;
  void setShapeIdentifiersA(int, int) override {}
  void setShapeIdentifiersB(int, int) override {}
  void addContactPoint(const btVector3& n, const btVector3&, btScalar d) override {
    found = true;
    normal_on_b = n;
    distance = d;
  }
};

TEST(CylinderFaceCollisionTest, TheGapAlongAnAxisIsNoMoreThanTheDistance) {
  // A pin (2 mm radius, 14 mm long) and a wedge like a piece of a hole's chamfered mouth.
  btCylinderShapeZ pin(btVector3(2.0, 2.0, 7.0));
  pin.setMargin(5e-5);
  btConvexHullShape wedge;
  for (const btVector3& v : {btVector3(2.1, -0.2, 0), btVector3(2.1, 0.2, 0), btVector3(3, -0.3, 0),
                             btVector3(3, 0.3, 0), btVector3(2.5, -0.25, 1),
                             btVector3(2.5, 0.25, 1), btVector3(3, -0.3, 1), btVector3(3, 0.3, 1)})
    wedge.addPoint(v, false);
  wedge.recalcLocalAabb();
  wedge.setMargin(5e-5);

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto unit = [&] {
    btVector3 v(u(rng), u(rng), u(rng));
    while (v.length2() < 1e-3) v = btVector3(u(rng), u(rng), u(rng));
    return v.normalized();
  };
  int separated = 0;
  int overlapping = 0;
  for (int trial = 0; trial < 400; ++trial) {
    btTransform X_WP(btQuaternion(unit(), 0.3 * u(rng)), btVector3(u(rng), u(rng), 3 * u(rng)));
    btTransform X_WW(btQuaternion(unit(), 0.3 * u(rng)), btVector3(u(rng), u(rng), u(rng)));
    btVoronoiSimplexSolver simplex;
    btGjkEpaPenetrationDepthSolver epa;
    btGjkPairDetector gjk(&pin, &wedge, &simplex, &epa);
    btGjkPairDetector::ClosestPointInput input;
    input.m_transformA = X_WP;
    input.m_transformB = X_WW;
    input.m_maximumDistanceSquared = BT_LARGE_FLOAT;
    Closest closest;
    gjk.getClosestPoints(input, closest, nullptr);
    ASSERT_TRUE(closest.found);
    for (int k = 0; k < 20; ++k) {
      EXPECT_LE(SupportGap(pin, X_WP, wedge, X_WW, unit()), closest.distance + 1e-9)
          << "trial " << trial;
    }
    const double along_normal = SupportGap(pin, X_WP, wedge, X_WW, closest.normal_on_b);
    EXPECT_LE(along_normal, closest.distance + 1e-9) << "trial " << trial;
    if (closest.distance > 0) {
      ++separated;
      EXPECT_NEAR(along_normal, closest.distance, 1e-6 + 1e-3 * closest.distance)
          << "trial " << trial;
    } else {
      ++overlapping;
    }
  }
  EXPECT_GT(separated, 50);
  EXPECT_GT(overlapping, 50);
}

}  // namespace
}  // namespace lama::physics
