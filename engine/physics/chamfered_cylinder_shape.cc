#include "engine/physics/chamfered_cylinder_shape.h"

#include <cmath>

namespace lama::physics {

ChamferedCylinderShapeZ::ChamferedCylinderShapeZ(double radius, double half_length, double chamfer,
                                                 double margin)
    : radius_(radius), half_length_(half_length), chamfer_(chamfer) {
  m_shapeType = CUSTOM_CONVEX_SHAPE_TYPE;
  m_collisionMargin = margin;
  // Offsetting the solid inwards by m moves the side and the ends by m and the 45-degree cone by
  // m along its normal, which is (2 - sqrt 2) m more chamfer on the smaller shape.
  inner_radius_ = radius - margin;
  inner_half_ = half_length - margin;
  inner_chamfer_ = chamfer + (2.0 - std::sqrt(2.0)) * margin;
  const btVector3 extent(radius, radius, half_length);
  setImplicitShapeDimensions(extent);
}

btVector3 ChamferedCylinderShapeZ::localGetSupportingVertexWithoutMargin(const btVector3& v) const {
  const double s = std::hypot(v.x(), v.y());
  const double z_sign = v.z() < 0 ? -1.0 : 1.0;
  if (s < 1e-300) return btVector3(0, 0, z_sign * inner_half_);
  // Of the side's rim (r, h - c) and the end's rim (r - c, h) on the side v points to, the one
  // farther along v: the side's when v leans more across the axis than along it.
  const bool side = s >= std::abs(v.z());
  const double rho = side ? inner_radius_ : inner_radius_ - inner_chamfer_;
  const double z = side ? inner_half_ - inner_chamfer_ : inner_half_;
  return btVector3(rho * v.x() / s, rho * v.y() / s, z_sign * z);
}

void ChamferedCylinderShapeZ::batchedUnitVectorGetSupportingVertexWithoutMargin(
    const btVector3* vectors, btVector3* out, int count) const {
  for (int i = 0; i < count; ++i) out[i] = localGetSupportingVertexWithoutMargin(vectors[i]);
}

void ChamferedCylinderShapeZ::calculateLocalInertia(btScalar mass, btVector3& inertia) const {
  // A plain cylinder's (the bodies' inertia comes from the part, not from here).
  const double r2 = radius_ * radius_;
  const double l2 = 4 * half_length_ * half_length_;
  inertia.setValue(mass * (3 * r2 + l2) / 12, mass * (3 * r2 + l2) / 12, mass * r2 / 2);
}

}  // namespace lama::physics
