#include "engine/spatial/interaction_volume.h"

#include <gtest/gtest.h>

#include <random>

#include "engine/common/units.h"

namespace lama::spatial {
namespace {

double In(const Interval& i, double u) { return i.lo + u * i.Length(); }

// A pose of the range for random parameters in [0, 1].
RigidTransform SamplePose(const PoseUncertainty& u, const Eigen::Vector3d& pivot,
                          std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0, 1);
  Eigen::Vector3d t(In(u.translation.Axis(0), unit(rng)), In(u.translation.Axis(1), unit(rng)),
                    In(u.translation.Axis(2), unit(rng)));
  const double r = u.xy_radius * std::sqrt(unit(rng));
  const double phi = 2 * kPi * unit(rng);
  t += Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), 0);
  return PoseUncertainty::Perturbation(pivot, t, In(u.rot_x, unit(rng)), In(u.rot_y, unit(rng)),
                                       In(u.rot_z, unit(rng)));
}

PoseUncertainty RandomUncertainty(std::mt19937& rng) {
  std::uniform_real_distribution<double> small(0, 0.3), angle(0, 0.6);
  PoseUncertainty u;
  u.translation =
      Box3({-small(rng), -small(rng), -small(rng)}, {small(rng), small(rng), small(rng)});
  u.xy_radius = small(rng) / 2;
  u.rot_x = {-angle(rng), angle(rng)};
  u.rot_y = {-angle(rng), angle(rng)};
  u.rot_z = {-angle(rng) * 4, angle(rng) * 4};  // up to a large turn about z (V.2.1's +-45 deg)
  return u;
}

TEST(InteractionVolumeTest, ContainsEverySampledPoseOfTheRange) {
  std::mt19937 rng(8);
  for (int trial = 0; trial < 40; ++trial) {
    const Primitive prim =
        trial % 2 ? Primitive::Cylinder(0.2, 0.7) : Primitive::Cuboid(0.6, 0.2, 0.3);
    const RigidTransform X_WC(RotationFromAngles(0.3 * trial, 0.1, 0.2),
                              Eigen::Vector3d(0.5, 0.2, 0.3));
    SpatialObject obj;
    obj.solids.push_back(MakeSolid("S", -1, prim, X_WC));
    const PoseUncertainty u = RandomUncertainty(rng);
    const Eigen::Vector3d pivot(0.4, 0.1, 0.2);
    const RigidTransform X_WB(RotationZ(0.2 * trial), Eigen::Vector3d(0, 0, 0));
    const SpatialObject iv = InteractionVolumeObject(obj, X_WB, pivot, u);
    ASSERT_EQ(iv.solids.size(), 1u);
    for (int s = 0; s < 100; ++s) {
      // The perturbation is in B's axes about the pivot.
      const RigidTransform X_BB = SamplePose(u, X_WB.inverse() * pivot, rng);
      const RigidTransform X = X_WB * X_BB * X_WB.inverse();
      for (const Eigen::Vector3d& v : obj.solids[0].poly_W.vertices()) {
        EXPECT_TRUE(iv.solids[0].poly_W.Contains(X * v, 1e-9)) << trial;
      }
    }
  }
}

TEST(InteractionVolumeTest, ATranslatedBoxIsTheExactMinkowskiSum) {
  PoseUncertainty u;
  u.translation = Box3({-0.1, -0.2, 0}, {0.1, 0.2, 0.05});
  const ConvexPolyhedron box =
      ConvexPolyhedron::FromBox(Box3::Around(Eigen::Vector3d::Zero(), {0.5, 0.5, 0.5}));
  EXPECT_NEAR(InteractionVolume(box, Eigen::Vector3d::Zero(), u).Volume(), 1.2 * 1.4 * 1.05, 1e-9);
}

TEST(InteractionVolumeTest, APinUnderTranslationStaysACylinder) {
  SpatialObject obj;
  obj.solids.push_back(MakeSolid("PIN", -1, Primitive::Cylinder(0.08, 0.5), RigidTransform()));
  PoseUncertainty u;
  u.translation = Box3({-0.001, -0.001, -0.2}, {0.001, 0.001, 0.2});
  const SpatialObject iv = InteractionVolumeObject(obj, {}, Eigen::Vector3d::Zero(), u);
  ASSERT_TRUE(iv.solids[0].cylinder);
  EXPECT_NEAR(iv.solids[0].cylinder->radius, 0.08 + 0.001 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(iv.solids[0].cylinder->half_length, 0.45, 1e-12);
}

TEST(InteractionVolumeTest, CascadedUncertaintyContainsEverySampledChain) {
  // Fig 5.6: A (a rod) uncertain by x about B's axis; B (a block) uncertain by y in C.
  std::mt19937 rng(12);
  for (int trial = 0; trial < 10; ++trial) {
    UncertainLink b;
    b.solids_L.solids.push_back(
        MakeSolid("B", -1, Primitive::Cuboid(0.4, 0.4, 0.4), RigidTransform()));
    b.X_PL = RigidTransform(RotationZ(0.1 * trial), Eigen::Vector3d(1, 0, 0));
    b.uncertainty = RandomUncertainty(rng);
    UncertainLink a;
    a.solids_L.solids.push_back(MakeSolid("A", -1, Primitive::Cuboid(0.1, 0.1, 1.0),
                                          RigidTransform(Eigen::Vector3d(0, 0, 0.5))));
    a.X_PL = RigidTransform(Eigen::Vector3d(0, 0, 0.2));
    a.uncertainty = RandomUncertainty(rng);
    const SpatialObject iv = CascadedInteractionVolume({b, a});
    for (int s = 0; s < 100; ++s) {
      const RigidTransform X_CB = SamplePose(b.uncertainty, b.X_PL.translation(), rng) * b.X_PL;
      const RigidTransform X_BA = SamplePose(a.uncertainty, a.X_PL.translation(), rng) * a.X_PL;
      auto inside = [&](const Eigen::Vector3d& p) {
        for (const Solid& solid : iv.solids) {
          if (solid.poly_W.Contains(p, 1e-9)) return true;
        }
        return false;
      };
      for (const Eigen::Vector3d& v : a.solids_L.solids[0].poly_W.vertices())
        EXPECT_TRUE(inside(X_CB * X_BA * v));
      for (const Eigen::Vector3d& v : b.solids_L.solids[0].poly_W.vertices())
        EXPECT_TRUE(inside(X_CB * v));
    }
  }
}

}  // namespace
}  // namespace lama::spatial
