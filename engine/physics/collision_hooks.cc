#include "engine/physics/collision_hooks.h"

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btCompoundCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCompoundCompoundCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/physics/shape_tag.h"

namespace lama::physics {
namespace {

// True when one of `a`'s planes has all of `b` outside it by more than the contact threshold plus
// what b can close on that plane in a step and a half (its velocity relative to a along the plane's
// normal, and both bodies' turning).
// X_WA and X_WB are a's and b's world transforms, v_ab b's velocity relative to a in a's frame,
// `turning` both bodies' turning speeds times their radii. *slack is set to how far the answer is
// from changing: by how much the separating plane clears b, or by how much the plane nearest to
// separating b falls short (infinite where no plane can).
bool SeparatedByPlaneOf(const ShapeTag& a, const btTransform& X_WA, const btCollisionShape* b_shape,
                        const btTransform& X_WB, const btVector3& v_ab, double turning,
                        double* slack) {
  *slack = std::numeric_limits<double>::infinity();
  if (a.plane_normals.empty() || !b_shape->isConvex()) return false;
  const CollisionSettings& cs = *a.settings;
  const btConvexShape* b_convex = static_cast<const btConvexShape*>(b_shape);
  const btTransform X_AB = X_WA.inverseTimes(X_WB);
  const btMatrix3x3 R_BA = X_AB.getBasis().transpose();
  const double reach = 1.5 * cs.time_step;
  for (std::size_t i = 0; i < a.plane_normals.size(); ++i) {
    const btVector3& n_A = a.plane_normals[i];
    const double approach = std::max(0.0, -n_A.dot(v_ab)) + turning;
    // The point of b deepest into the plane: b's support along -n.
    const btVector3 s_B = b_convex->localGetSupportingVertex(R_BA * -n_A);
    const double depth = n_A.dot(X_AB * s_B);
    const double limit = a.plane_offsets[i] + cs.cull_distance + reach * approach;
    if (depth > limit) {
      *slack = depth - limit;
      return true;
    }
    *slack = std::min(*slack, limit - depth);
  }
  return false;
}

// The velocities SeparatedByPlaneOf takes, both ways: b's relative to a in a's frame, a's
// relative to b in b's (zero unless both are rigid bodies), and the two bodies' turning speeds
// times their radii (the same sum either way: addition commutes, bit for bit).
void Closing(const ShapeTag& a, const btTransform& X_WA, const ShapeTag& b, const btTransform& X_WB,
             btVector3* v_ab, btVector3* v_ba, double* turning) {
  const btRigidBody* ra = btRigidBody::upcast(a.object);
  const btRigidBody* rb = btRigidBody::upcast(b.object);
  *v_ab = btVector3(0, 0, 0);
  *v_ba = btVector3(0, 0, 0);
  *turning = 0.0;
  if (ra != nullptr && rb != nullptr) {
    *v_ab = X_WA.getBasis().transpose() * (rb->getLinearVelocity() - ra->getLinearVelocity());
    *v_ba = X_WB.getBasis().transpose() * (ra->getLinearVelocity() - rb->getLinearVelocity());
    *turning = ra->getAngularVelocity().length() * a.body_radius +
               rb->getAngularVelocity().length() * b.body_radius;
  }
}

bool ChildPairFilter(const btCollisionShape* a, const btCollisionShape* b) {
  return ShapesMayTouch(a, b);
}

// Rolling and spinning resistance against fixed bodies (the table, the pedestal, fixtures), as a
// length (m): a numerical stabilizer, not a measured coefficient. A cylinder lying on the table
// touches it along a line that Bullet holds with a few manifold points; yawed off the table's axes
// a 0.161 in pin then rolls away, accelerating (to 7 in in 5 s; in 19 of 20 sampled poses with
// none, 1 of 20 with 1e-4 m, none with 2e-4 m: docs/physics.md). Contacts between moving bodies
// (the fits, a part clamped in the jaws) get none, so the insertion physics is unchanged.
constexpr double kStaticRollingResistanceM = 2e-4;

// Friction per pair of materials (the scene's table), restitution zero: the parts are steel,
// iron and aluminium moved slowly; nothing bounces in the thesis's world.
bool OnContactAdded(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int, int,
                    const btCollisionObjectWrapper* w1, int, int) {
  const ShapeTag* t0 = TagOf(w0->getCollisionShape());
  const ShapeTag* t1 = TagOf(w1->getCollisionShape());
  if (t0 != nullptr && t1 != nullptr && t0->friction != nullptr) {
    cp.m_combinedFriction = t0->friction->Get(t0->material, t1->material);
  }
  cp.m_combinedRestitution = 0.0;
  if (w0->getCollisionObject()->isStaticObject() || w1->getCollisionObject()->isStaticObject()) {
    cp.m_combinedRollingFriction = kStaticRollingResistanceM;
    cp.m_combinedSpinningFriction = kStaticRollingResistanceM;
  }
  return true;
}

}  // namespace

CullStart CullKind(const btCollisionShape* a, const btCollisionShape* b) {
  const ShapeTag* ta = TagOf(a);
  const ShapeTag* tb = TagOf(b);
  if (ta == nullptr || tb == nullptr || ta->settings == nullptr) return CullStart::kMayTouch;
  if (ta->ignore_body == tb->body || tb->ignore_body == ta->body) return CullStart::kIgnored;
  return CullStart::kPlanes;
}

void CountCulled(const btCollisionShape* a) { ++TagOf(a)->settings->piece_pairs; }

CullAnswer CullByPlanes(const btCollisionShape* a, const btTransform& X_WA,
                        const btCollisionShape* b, const btTransform& X_WB) {
  const ShapeTag& ta = *TagOf(a);
  const ShapeTag& tb = *TagOf(b);
  btVector3 v_ab;
  btVector3 v_ba;
  double turning = 0.0;
  Closing(ta, X_WA, tb, X_WB, &v_ab, &v_ba, &turning);
  CullAnswer answer;
  answer.slack_b = std::numeric_limits<double>::infinity();
  if (SeparatedByPlaneOf(ta, X_WA, b, X_WB, v_ab, turning, &answer.slack_a)) {
    answer.touch = false;
    answer.culled_by_a = true;
  } else if (SeparatedByPlaneOf(tb, X_WB, a, X_WA, v_ba, turning, &answer.slack_b)) {
    answer.touch = false;
  }
  return answer;
}

bool ShapesMayTouch(const btCollisionShape* a, const btCollisionShape* b) {
  const CullStart kind = CullKind(a, b);
  if (kind == CullStart::kMayTouch) return true;
  CountCulled(a);
  if (kind == CullStart::kIgnored) return false;
  return CullByPlanes(a, TagOf(a)->WorldTransform(), b, TagOf(b)->WorldTransform()).touch;
}

void InstallCollisionHooks(double contact_breaking_threshold, double deactivation_time) {
  gContactBreakingThreshold = contact_breaking_threshold;
  gDeactivationTime = deactivation_time;
  gCompoundChildShapePairCallback = &ChildPairFilter;
  gCompoundCompoundChildShapePairCallback = &ChildPairFilter;
  gContactAddedCallback = &OnContactAdded;
}

}  // namespace lama::physics
