#include "engine/geometry/rigid_transform.h"

#include <gtest/gtest.h>

#include <random>

#include "engine/common/error.h"
#include "engine/common/units.h"

namespace lama {
namespace {

// Seeded random rotations and transforms for the property tests below.
class RandomFrames {
 public:
  explicit RandomFrames(unsigned seed) : rng_(seed) {}
  Eigen::Vector3d Angles() {
    std::uniform_real_distribution<double> a(-kPi, kPi);
    std::uniform_real_distribution<double> b(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
    return {a(rng_), b(rng_), a(rng_)};
  }
  Eigen::Vector3d Point() {
    std::uniform_real_distribution<double> d(-5, 5);
    return {d(rng_), d(rng_), d(rng_)};
  }
  RigidTransform Transform() { return RigidTransform::FromAnglesOffset(Angles(), Point()); }

 private:
  std::mt19937_64 rng_;
};

TEST(RigidTransformTest, IdentityByDefault) {
  RigidTransform X;
  EXPECT_TRUE(X.rotation().isIdentity());
  EXPECT_TRUE(X.translation().isZero());
}

TEST(RigidTransformTest, CompositionMatchesPointByPoint) {
  RandomFrames r(1);
  for (int i = 0; i < 200; ++i) {
    const RigidTransform X_AB = r.Transform();
    const RigidTransform X_BC = r.Transform();
    const Eigen::Vector3d p_C = r.Point();
    const Eigen::Vector3d via = X_AB * (X_BC * p_C);
    const Eigen::Vector3d composed = (X_AB * X_BC) * p_C;
    EXPECT_LT((via - composed).norm(), 1e-12);
  }
}

TEST(RigidTransformTest, InverseUndoes) {
  RandomFrames r(2);
  for (int i = 0; i < 200; ++i) {
    const RigidTransform X = r.Transform();
    EXPECT_TRUE((X * X.inverse()).IsApprox(RigidTransform(), 1e-12));
    EXPECT_TRUE((X.inverse() * X).IsApprox(RigidTransform(), 1e-12));
    const Eigen::Vector3d p = r.Point();
    EXPECT_LT((X.inverse() * (X * p) - p).norm(), 1e-12);
  }
}

TEST(RigidTransformTest, CompositionIsAssociative) {
  RandomFrames r(3);
  const RigidTransform A = r.Transform(), B = r.Transform(), C = r.Transform();
  EXPECT_TRUE(((A * B) * C).IsApprox(A * (B * C), 1e-12));
}

TEST(EulerAnglesTest, RoundTripAwayFromGimbalLock) {
  RandomFrames r(4);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d a = r.Angles();
    const Eigen::Vector3d back = AnglesFromRotation(RotationFromAngles(a));
    EXPECT_LT((back - a).norm(), 1e-9) << a.transpose() << " -> " << back.transpose();
  }
}

TEST(EulerAnglesTest, RoundTripOfTheRotationAtGimbalLock) {
  for (double b : {kPi / 2, -kPi / 2}) {
    for (double a : {0.0, 0.3, -1.2}) {
      const Eigen::Matrix3d R = RotationFromAngles(a, b, 0.7);
      const Eigen::Matrix3d back = RotationFromAngles(AnglesFromRotation(R));
      EXPECT_LT((back - R).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

TEST(EulerAnglesTest, ConventionIsFixedAxesXThenYThenZ) {
  // R = Rz(c) Ry(b) Rx(a): rotate about x first, then about the fixed y, then the fixed z.
  const double a = 0.3, b = -0.4, c = 1.1;
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(c, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_LT((RotationFromAngles(a, b, c) - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(EulerAnglesTest, ThesisExamples) {
  // Appendix 1: (DEGREE (0. 0. 90.)) is the table's reff rotated 90 degrees about z.
  const Eigen::Matrix3d R = RotationFromAngles(0, 0, Degrees(90));
  EXPECT_LT((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  // II.3: (ANGLES 0 pi/2 0) turns the cylinder's z axis perpendicular to the bar's z, along x.
  const Eigen::Matrix3d L = RotationFromAngles(0, kPi / 2, 0);
  EXPECT_LT((L * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 1e-15);
}

TEST(RigidTransformTest, RejectsNonRotation) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  M(0, 0) = -1;  // a reflection
  EXPECT_THROW(RigidTransform(M, Eigen::Vector3d::Zero()), InternalError);
  M = Eigen::Matrix3d::Identity() * 2;
  EXPECT_THROW(RigidTransform(M, Eigen::Vector3d::Zero()), InternalError);
}

TEST(MinimalRotationTest, TakesFromToToAndIsSmallest) {
  RandomFrames r(5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d f = r.Point().normalized();
    const Eigen::Vector3d t = r.Point().normalized();
    const Eigen::Matrix3d R = MinimalRotation(f, t);
    EXPECT_LT((R * f - t).norm(), 1e-12);
    // The rotation angle equals the angle between the vectors.
    const double angle = Eigen::AngleAxisd(R).angle();
    EXPECT_NEAR(angle, std::acos(std::clamp(f.dot(t), -1.0, 1.0)), 1e-9);
  }
  const Eigen::Matrix3d half = MinimalRotation(Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ());
  EXPECT_LT((half * Eigen::Vector3d::UnitZ() + Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

TEST(WrapAngleTest, IntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5), 0.5, 1e-15);
}

}  // namespace
}  // namespace lama
