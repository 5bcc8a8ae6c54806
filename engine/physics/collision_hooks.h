#pragma once
// Internal to engine/physics (includes Bullet): Bullet's process-wide hooks, set by every world.
//
// Bullet offers these only as globals: the contact breaking threshold, the filters that decide
// which child pairs of compound shapes reach the narrow phase, and the callback that sets a new
// contact's friction. The hooks here are stateless: everything they need comes from the ShapeTag
// in each shape's user pointer, so several worlds can exist at once, provided they use the same
// contact threshold (every world sets it from WorldSettings; the robot uses the defaults).

#include <btBulletDynamicsCommon.h>

namespace lama::physics {

// Sets gContactBreakingThreshold (Bullet units) and gDeactivationTime (s), and installs the
// culling and friction hooks.
void InstallCollisionHooks(double contact_breaking_threshold, double deactivation_time);

// Culling: false when a plane of one shape separates the other by more than the pair's reach.
// Exposed for tests.
bool ShapesMayTouch(const btCollisionShape* a, const btCollisionShape* b);

// ShapesMayTouch in parts, for callers that remember its answers (compound_pair_collision.h).
// CullKind answers what needs no geometry:
enum class CullStart {
  kMayTouch,  // a shape has no tag: no culling
  kIgnored,   // one ignores the other's body (the fingers and the part they hold)
  kPlanes,    // up to the planes
};
CullStart CullKind(const btCollisionShape* a, const btCollisionShape* b);
// Counts a pair of tagged shapes as put to the culling (CollisionSettings::piece_pairs).
void CountCulled(const btCollisionShape* a);
// The planes' answer, and how far it was from changing, for each shape's planes: by how much the
// separating plane cleared the other shape, or by how much the plane nearest to separating it
// fell short (Bullet units; infinite where no plane can separate, or where b's planes were not
// tried because a's separate).
struct CullAnswer {
  bool touch = true;
  bool culled_by_a = false;  // not touching: a's planes separate (else b's)
  double slack_a = 0.0;
  double slack_b = 0.0;
};
CullAnswer CullByPlanes(const btCollisionShape* a, const btTransform& X_WA,
                        const btCollisionShape* b, const btTransform& X_WB);

}  // namespace lama::physics
