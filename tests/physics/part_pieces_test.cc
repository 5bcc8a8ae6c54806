#include "engine/physics/part_pieces.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/common/units.h"
#include "engine/model/loader.h"

namespace lama::physics {
namespace {

const SceneModel& Parts() {
  static const SceneModel scene =
      LoadScene(std::string(LAMA_SOURCE_DIR) + "/scenes/enya15_parts.yaml");
  return scene;
}

// The rod's pieces with the sides the scene calls for.
std::vector<CollisionPiece> RodPieces(const Part& rod) {
  DecompositionOptions opt;
  opt.sides = ChooseSides(Parts(), rod, 0.1, 0.001);
  return DecomposePart(rod, opt);
}

double TotalVolume(const std::vector<CollisionPiece>& pieces) {
  double v = 0;
  for (const CollisionPiece& p : pieces) v += p.volume_in3;
  return v;
}

// A point of C is covered by some piece (inside all of its face planes).
bool Covered(const std::vector<CollisionPiece>& pieces, int component, const Eigen::Vector3d& p) {
  for (const CollisionPiece& piece : pieces) {
    if (piece.component != component || piece.shape != PieceShape::kConvexHull) continue;
    bool inside = true;
    for (const PieceFace& f : piece.faces) {
      if (f.normal_C.dot(p) > f.offset + 1e-12) {
        inside = false;
        break;
      }
    }
    if (inside) return true;
  }
  return false;
}

TEST(SidesTest, CornersStayBelowTheGap) {
  // The rod's small-end hole: radius 0.081 in, 0.0005 in clearance: a tenth of it is 5e-5 in.
  const int n = SidesForCornerGap(0.081, 5e-5, 8);
  EXPECT_EQ(n % 4, 0);
  EXPECT_LE(0.081 * (1 / std::cos(kPi / n) - 1), 5e-5);
  EXPECT_GT(0.081 * (1 / std::cos(kPi / (n - 4)) - 1), 5e-5);
  EXPECT_EQ(SidesForCornerGap(0.081, 1.0, 8), 8);  // never fewer than asked for
}

TEST(SidesTest, TightestClearanceComesFromTheScene) {
  EXPECT_NEAR(TightestClearance(Parts(), 0.081), 0.0005, 1e-12);  // the pin in the small end
  EXPECT_TRUE(std::isinf(TightestClearance(Parts(), 0.05)));      // nothing that thin
  const Part& rod = Parts().part(Parts().FindPart("PISTON-ROD"));
  const std::vector<int> sides = ChooseSides(Parts(), rod, 0.1, 0.001);
  const int hole = rod.FindComponent("PIN-END-HOLE");
  const int host = rod.FindComponent("PIN-END-CYL");
  EXPECT_LE(0.081 * (1 / std::cos(kPi / sides[hole]) - 1), 0.1 * 0.0005);
  EXPECT_EQ(sides[host], sides[hole]);  // coaxial: clean sectors
}

TEST(DecomposeTest, RingAroundACoaxialHoleIsOneSectorPerSide) {
  const Part& rod = Parts().part(Parts().FindPart("PISTON-ROD"));
  const std::vector<CollisionPiece> pieces = RodPieces(rod);
  const std::vector<int> sides = ChooseSides(Parts(), rod, 0.1, 0.001);
  const int host = rod.FindComponent("PIN-END-CYL");
  const int hole = rod.FindComponent("PIN-END-HOLE");
  int count = 0;
  double volume = 0;
  for (const CollisionPiece& p : pieces) {
    if (p.component != host) continue;
    ++count;
    volume += p.volume_in3;
    ASSERT_EQ(p.shape, PieceShape::kConvexHull);
    ASSERT_EQ(p.hole_faces.size(), 1u);
    const PieceFace& f = p.faces[static_cast<std::size_t>(p.hole_faces[0])];
    EXPECT_EQ(f.origin.component, hole);
    EXPECT_EQ(f.origin.feature, FeatureKind::kSide);
    // The face is tangent to the true hole; its normal points out of the piece, into the hole.
    EXPECT_NEAR(f.offset, -0.081, 1e-12);
    EXPECT_NEAR(f.normal_C.z(), 0.0, 1e-12);
  }
  const int n = sides[static_cast<std::size_t>(hole)];
  EXPECT_EQ(count, n);
  // Annulus between the two circumscribed polygons.
  const double ring = n * std::tan(kPi / n) * (0.134 * 0.134 - 0.081 * 0.081) * 0.16;
  EXPECT_NEAR(volume, ring, 1e-9);
  // The bar and the shaft end are there too; nothing of the part is lost.
  EXPECT_GT(TotalVolume(pieces), volume);
}

TEST(DecomposeTest, PistonPiecesCoverTheMaterialAndNotTheHoles) {
  const Part& piston = Parts().part(Parts().FindPart("PISTON"));
  DecompositionOptions opt;
  opt.sides = ChooseSides(Parts(), piston, 0.1, 0.001);
  const std::vector<CollisionPiece> pieces = DecomposePart(piston, opt);
  const int body = piston.FindComponent("BODY");
  EXPECT_GT(pieces.size(), 50u);
  EXPECT_LT(pieces.size(), 2000u);
  // Sample points: inside a hole -> no piece; in the material -> some piece.
  const RigidTransform X_body_hole = piston.component(body).X_PC.inverse() *
                                     piston.component(piston.FindComponent("PIN-HOLE")).X_PC;
  EXPECT_FALSE(Covered(pieces, body, X_body_hole * Eigen::Vector3d(0.02, 0.0, 0.25)));  // pin-hole
  EXPECT_FALSE(Covered(pieces, body, Eigen::Vector3d(0, 0.1, -0.1)));                   // cavity
  EXPECT_TRUE(Covered(pieces, body, Eigen::Vector3d(0, 0, 0.24)));                      // crown
  EXPECT_TRUE(Covered(pieces, body, X_body_hole * Eigen::Vector3d(0.09, 0.0, 0.25)));   // boss
  EXPECT_TRUE(Covered(pieces, body, Eigen::Vector3d(0.0, 0.28, -0.2)));                 // skirt
  // The far boss's mouth chamfer: c = 0.015 in at z -0.2345 of the pin-hole.
  EXPECT_EQ(piston.component(piston.FindComponent("PIN-HOLE")).primitive.mouth_chamfer, 0.015);
  EXPECT_FALSE(Covered(pieces, body, X_body_hole * Eigen::Vector3d(0.0, 0.09, -0.237)));  // ring
  EXPECT_TRUE(Covered(pieces, body, X_body_hole * Eigen::Vector3d(0.0, 0.09, -0.252)));   // bore
  EXPECT_TRUE(Covered(pieces, body, X_body_hole * Eigen::Vector3d(0.0, 0.09, 0.237)));    // near
  // The chamfer's faces are the hole's side, slanted at 45 degrees; no piece boundary crosses the
  // bore at the chamfer's end.
  int slanted = 0;
  const int pin_hole = piston.FindComponent("PIN-HOLE");
  const Eigen::Vector3d axis_body = X_body_hole.rotation().col(2);
  for (const CollisionPiece& piece : pieces) {
    for (const PieceFace& f : piece.faces) {
      const double along = std::abs(f.normal_C.dot(axis_body));
      if (f.origin.kind == FaceOrigin::Kind::kHole && f.origin.component == pin_hole &&
          std::abs(along - std::sqrt(0.5)) < 0.02) {
        ++slanted;
        EXPECT_EQ(f.origin.feature, FeatureKind::kSide);
      }
      if (f.origin.kind == FaceOrigin::Kind::kInternal && along > 0.999) {
        for (const Eigen::Vector3d& v : f.polygon_C) {
          const Eigen::Vector3d q = X_body_hole.inverse() * v;
          EXPECT_FALSE(std::abs(q.z() + 0.2495) < 1e-6 && q.head<2>().norm() < 0.1)
              << "a piece boundary across the bore at the chamfer's end";
        }
      }
    }
  }
  EXPECT_GE(slanted, opt.sides[static_cast<std::size_t>(pin_hole)]);
  // Total volume: the body's polygon prism minus the holes' (overlapping) volumes, estimated by
  // sampling a grid.
  int inside = 0;
  int total = 0;
  const int k = 24;
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      for (int l = 0; l < k; ++l) {
        const Eigen::Vector3d p(-0.2945 + 0.589 * (i + 0.5) / k, -0.2945 + 0.589 * (j + 0.5) / k,
                                -0.275 + 0.55 * (l + 0.5) / k);
        ++total;
        if (Covered(pieces, body, p)) ++inside;
        // Consistency: covered exactly when in the body and in no hole.
        bool material = piston.component(body).primitive.ContainsPoint(p);
        for (const Component& c : piston.components) {
          if (!c.primitive.is_hole()) continue;
          const RigidTransform X = piston.component(body).X_PC.inverse() * c.X_PC;
          if (c.primitive.ContainsPoint(X.inverse() * p, 1e-4)) material = false;
        }
        // The far boss's mouth chamfer (c = 0.015 at z -0.2345 of the pin-hole, opening towards
        // +z): the 45-degree cone from r + c at the mouth to r c into the bore.
        {
          const Component& ph = piston.component(piston.FindComponent("PIN-HOLE"));
          const Eigen::Vector3d q = X_body_hole.inverse() * p;
          const double c = ph.primitive.mouth_chamfer;
          const double into = -0.2345 - q.z();  // depth into the bore from the mouth
          const double cone = ph.primitive.radius + c - into - q.head<2>().norm();
          if (into >= -2e-3 && into <= c + 2e-3 && std::abs(cone) < 2e-3) continue;
          if (into >= 0 && into <= c && cone > 0) material = false;
        }
        const double rho = p.head<2>().norm();
        if (std::abs(rho - 0.2945) < 2e-3) continue;  // polygon vs circle at the skirt
        bool near_hole = false;
        for (const Component& c : piston.components) {
          if (!c.primitive.is_hole()) continue;
          const RigidTransform X = piston.component(body).X_PC.inverse() * c.X_PC;
          const Eigen::Vector3d q = X.inverse() * p;
          if (c.primitive.ContainsPoint(q, 2e-3) && !c.primitive.ContainsPoint(q, -2e-3))
            near_hole = true;
        }
        if (near_hole) continue;
        EXPECT_EQ(Covered(pieces, body, p), material) << p.transpose();
      }
    }
  }
  EXPECT_GT(inside, total / 10);
}

TEST(DecomposeTest, ClassifiesContactsOnPieces) {
  const Part& rod = Parts().part(Parts().FindPart("PISTON-ROD"));
  const std::vector<CollisionPiece> pieces = RodPieces(rod);
  const int host = rod.FindComponent("PIN-END-CYL");
  const int hole = rod.FindComponent("PIN-END-HOLE");
  for (const CollisionPiece& p : pieces) {
    if (p.component != host) continue;
    const PieceFace& f = p.faces[static_cast<std::size_t>(p.hole_faces[0])];
    const Eigen::Vector3d radial = -f.normal_C;  // from the axis into the material
    const Eigen::Vector3d on_hole = radial * 0.081;
    const PieceFeature a = ClassifyPoint(rod, p, on_hole, -radial);
    EXPECT_EQ(a.component, hole);
    EXPECT_EQ(a.feature, FeatureKind::kSide);
    const PieceFeature b = ClassifyPoint(rod, p, radial * 0.11 + Eigen::Vector3d(0, 0, 0.08),
                                         Eigen::Vector3d::UnitZ());
    EXPECT_EQ(b.component, host);
    EXPECT_EQ(b.feature, FeatureKind::kTop);
    const PieceFeature c = ClassifyPoint(rod, p, radial * 0.134, radial);
    EXPECT_EQ(c.component, host);
    EXPECT_EQ(c.feature, FeatureKind::kSide);
    // On the hole's mouth (the edge with the end face) the normal decides.
    const Eigen::Vector3d mouth = radial * 0.081 + Eigen::Vector3d(0, 0, 0.08);
    EXPECT_EQ(ClassifyPoint(rod, p, mouth, -radial).component, hole);
    EXPECT_EQ(ClassifyPoint(rod, p, mouth, Eigen::Vector3d::UnitZ()).feature, FeatureKind::kTop);
  }
}

TEST(DecomposeTest, ClassifiesBoxCornersByTheNormal) {
  const Eigen::Vector3d half(0.25, 0.2, 0.15);
  const Eigen::Vector3d corner(0.25, -0.2, -0.15);
  EXPECT_EQ(ClassifyBoxPoint(half, corner, -Eigen::Vector3d::UnitZ()), FeatureKind::kBottom);
  EXPECT_EQ(ClassifyBoxPoint(half, corner, Eigen::Vector3d::UnitX()), FeatureKind::kFront);
  EXPECT_EQ(ClassifyBoxPoint(half, corner, -Eigen::Vector3d::UnitY()), FeatureKind::kRight);
  EXPECT_EQ(ClassifyBoxPoint(half, Eigen::Vector3d(0, 0, 0.14), Eigen::Vector3d::UnitX()),
            FeatureKind::kTop);  // far from the other faces: the nearest wins
  // A speculative corner contact of the rod's bar on the piston's boss (seed 3's push): its point
  // on the RIGHT face, 2.2e-4 in from the BACK face pressed on the boss, with the boss's normal.
  const Eigen::Vector3d bar(0.1, 0.1, 0.31);
  const Eigen::Vector3d off_the_edge(-0.09978, -0.1, -0.194);
  const Eigen::Vector3d boss_normal = Eigen::Vector3d(-1, -0.0025, 0).normalized();
  EXPECT_EQ(ClassifyBoxPoint(bar, off_the_edge, boss_normal), FeatureKind::kBack);
  EXPECT_EQ(ClassifyBoxPoint(bar, off_the_edge, boss_normal, 2e-4), FeatureKind::kRight);
}

}  // namespace
}  // namespace lama::physics

namespace lama::physics {
namespace {

TEST(ClassifyTest, AChamferBelongsToItsEnd) {
  Part pin;
  pin.name = "P";
  Component c;
  c.name = "PIN";
  c.primitive = Primitive::Cylinder(0.08, 0.5);
  c.primitive.chamfer = 0.01;
  pin.components.push_back(c);
  DecompositionOptions opt;
  const std::vector<CollisionPiece> pieces = DecomposePart(pin, opt);
  ASSERT_EQ(pieces.size(), 1u);  // one exact (chamfered) cylinder
  ASSERT_EQ(pieces[0].shape, PieceShape::kCylinder);
  EXPECT_EQ(pieces[0].chamfer, 0.01);
  const Eigen::Vector3d cone_n = Eigen::Vector3d(1, 0, 1).normalized();
  // Halfway down the top chamfer's cone, and on the bottom one.
  EXPECT_EQ(ClassifyPoint(pin, pieces[0], {0.075, 0, 0.245}, cone_n).feature, FeatureKind::kTop);
  EXPECT_EQ(
      ClassifyPoint(pin, pieces[0], {0, -0.075, -0.245}, Eigen::Vector3d(0, -1, -1).normalized())
          .feature,
      FeatureKind::kBottom);
  // On the side just before the chamfer, and on the end face.
  EXPECT_EQ(ClassifyPoint(pin, pieces[0], {0.08, 0, 0.238}, Eigen::Vector3d::UnitX()).feature,
            FeatureKind::kSide);
  EXPECT_EQ(ClassifyPoint(pin, pieces[0], {0.02, 0, 0.25}, Eigen::Vector3d::UnitZ()).feature,
            FeatureKind::kTop);
}

}  // namespace
}  // namespace lama::physics
