#pragma once
// Internal to engine/physics (includes Bullet): what every collision shape of the world carries in
// its user pointer, so that the process-wide Bullet hooks (collision_hooks.h) and the exact
// pin-in-hole contact (cylinder_face_collision.h) can work from the shapes alone, and contacts map
// back to (body, component, feature).

#include <btBulletDynamicsCommon.h>

#include <vector>

#include "engine/physics/part_pieces.h"

namespace lama::physics {

// Coulomb coefficients between the world's materials (scaled by the friction fault factor).
struct FrictionTable {
  std::vector<std::string> materials;
  std::vector<double> mu;  // row-major, materials.size() squared
  double Get(int a, int b) const {
    if (a < 0 || b < 0) return mu.empty() ? 0.3 : mu[0];
    return mu[static_cast<std::size_t>(a) * materials.size() + static_cast<std::size_t>(b)];
  }
};

// Thresholds the hooks use, in Bullet units (mm, s).
struct CollisionSettings {
  double cull_distance = 0.0;    // pairs farther apart than this are not handed to the narrow phase
  double exact_threshold = 0.0;  // exact contacts are added closer than this (+ approach)
  bool exact_enabled = true;
  double exact_max_tilt = 0.25;       // rad: beyond it a pin is left to GJK
  double exact_edge_tolerance = 0.0;  // penetration at a face's edge that still counts as inside
  double time_step = 0.0;
  // Pair evaluations by the exact contact and by GJK (the fallback), for the benchmark, and the
  // pairs of compound pieces the collision filter was asked about (collision_hooks.h).
  mutable long exact_pairs = 0;
  mutable long gjk_pairs = 0;
  mutable long separated_pairs = 0;  // ... and those spared it: shown beyond any contact
  mutable long piece_pairs = 0;
  mutable long pair_lists = 0;  // lists of piece pairs made (compound_pair_collision.h)
  bool remember_culling = true;
  mutable long culling_remembered = 0;  // ... answers given again from memory (CullHolds)
};

// A hole face of a piece (part_pieces.h) in Bullet units, made once for the exact pin-in-hole
// contact (cylinder_face_collision.h: MakeHoleFaces), which works from these at every call.
struct HoleFace {
  btVector3 n_out{0, 0, 1};        // unit, out of the piece: into the hole
  double w = 0.0;                  // -n_out . x on the face
  std::vector<btVector3> polygon;  // the face's corners, in order
  // Per edge, polygon[i] to polygon[i + 1]: the normal in the face's plane pointing into the face,
  // and the unit along the edge.
  std::vector<btVector3> inward;
  std::vector<btVector3> along;
};

struct ShapeTag {
  const btCollisionObject* object = nullptr;      // the body this shape belongs to
  btTransform X_BS = btTransform::getIdentity();  // the shape in the body's centre-of-mass frame
  int body = -1;
  int child = -1;      // index in the body's compound
  int component = -1;  // the part component (parts) or the box index (box bodies)
  int material = -1;   // index into the friction table
  const CollisionPiece* piece = nullptr;  // parts: the piece this shape is (faces in C, inches)
  std::vector<HoleFace> hole_faces;       // ... its piece->hole_faces, in that order
  // Planes n . x <= d of the shape in its own frame (Bullet units), for culling: a box's faces or a
  // piece's faces. Empty for cylinders.
  std::vector<btVector3> plane_normals;
  std::vector<double> plane_offsets;
  double plane_normal_length = 1.0;  // the longest of plane_normals (unit, to rounding)
  const FrictionTable* friction = nullptr;
  const CollisionSettings* settings = nullptr;
  // This shape does not collide with that body (the fingers and the part they hold).
  int ignore_body = -1;
  double body_radius = 0.0;  // bounding sphere of the body about its centre of mass (Bullet units)

  btTransform WorldTransform() const { return object->getWorldTransform() * X_BS; }
};

inline const ShapeTag* TagOf(const btCollisionShape* shape) {
  return shape == nullptr ? nullptr : static_cast<const ShapeTag*>(shape->getUserPointer());
}

// How far any point of a body can move in one step at its present velocity (Bullet units).
inline double StepTravel(const btCollisionObject* object, double radius, double dt) {
  const btRigidBody* b = btRigidBody::upcast(object);
  if (b == nullptr) return 0.0;
  return (b->getLinearVelocity().length() + b->getAngularVelocity().length() * radius) * dt;
}

// The distance within which two bodies' pieces are paired and contacts made: the contact
// threshold plus what they can close in a step and a half, so that an approaching contact is made
// (and solved) the step before it is reached instead of being found already penetrating.
inline double ReachDistance(const CollisionSettings& cs, double travel_a, double travel_b) {
  return cs.cull_distance + 1.5 * (travel_a + travel_b);
}
inline double ReachDistance(const CollisionSettings& cs, const ShapeTag& a, const ShapeTag& b) {
  return ReachDistance(cs, StepTravel(a.object, a.body_radius, cs.time_step),
                       StepTravel(b.object, b.body_radius, cs.time_step));
}

}  // namespace lama::physics
