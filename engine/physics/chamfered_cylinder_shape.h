#pragma once
// Internal to engine/physics (includes Bullet): a cylinder along z with a 45-degree chamfer on both
// ends, as one smooth convex shape: the convex hull of its side's two rims (radius r at
// z = +-(h - c)) and its ends' two rims (radius r - c at z = +-h).
//
// Why one shape: a compound of a cylinder and two chamfer hulls has internal faces where they
// meet, and GJK then finds contacts whose normals point along the pin out of those faces - an edge
// sliding over the junction (a boss's mouth over the pin) stopped the pin (measured on the piston's
// last push). Bullet's GJK takes a cylinder's support point from its type, not from a virtual call,
// so this shape has its own type (CUSTOM_CONVEX_SHAPE_TYPE) and its own support function. Like
// Bullet's cylinder its margin lies inside it: the stated size is kept, the edges rounded by it.

#include <btBulletDynamicsCommon.h>

namespace lama::physics {

class ChamferedCylinderShapeZ : public btConvexInternalShape {
 public:
  // Radius, half length and chamfer in Bullet units; the margin is set here and kept inside.
  ChamferedCylinderShapeZ(double radius, double half_length, double chamfer, double margin);

  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& v) const override;
  void batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* vectors, btVector3* out,
                                                         int count) const override;
  void calculateLocalInertia(btScalar mass, btVector3& inertia) const override;
  void setMargin(btScalar) override {}  // fixed at construction: the inner size depends on it
  const char* getName() const override { return "ChamferedCylinderZ"; }

  double radius() const { return radius_; }            // the stated size (margin included)
  double half_length() const { return half_length_; }  // of the whole cylinder
  double chamfer() const { return chamfer_; }

 private:
  double radius_;
  double half_length_;
  double chamfer_;
  // The inner shape, whose Minkowski sum with a ball of the margin is the stated one.
  double inner_radius_;
  double inner_half_;
  double inner_chamfer_;
};

}  // namespace lama::physics
