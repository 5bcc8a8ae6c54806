#pragma once
// Internal to engine/physics (includes Bullet): the collision of two compound bodies (every body is
// one: a part of its convex pieces, part_pieces.h, the hand or a fixture of its boxes), registered
// with the dispatcher in place of Bullet's btCompoundCompoundCollisionAlgorithm.
//
// Why: Bullet walks both bodies' trees of piece boxes every step to find the pairs of pieces whose
// boxes overlap. A pin in the piston's bores overlaps 240 of its 291 pieces, and the walk alone
// was an eighth of a step while parts slid in each other's holes (docs/run.md). Here the walk is
// done with the boxes grown by a skin, and its list of piece pairs is kept while the two bodies
// have moved less than the skin relative to each other: until then no pair of pieces closer than
// the boxes' growth (grown_shapes.h: beyond any contact) is missing from it. Each step then does
// for the listed pairs what Bullet's does for the pairs it finds: tests their boxes, asks the
// collision filter, and runs (or makes) the pair's algorithm; a pair whose boxes no longer overlap
// loses it, as in Bullet.

#include <BulletCollision/CollisionDispatch/btActivatingCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionCreateFunc.h>
#include <btBulletDynamicsCommon.h>

#include <array>
#include <vector>

#include "engine/physics/collision_hooks.h"

namespace lama::physics {

class CompoundPairAlgorithm : public btActivatingCollisionAlgorithm {
 public:
  CompoundPairAlgorithm(const btCollisionAlgorithmConstructionInfo& ci,
                        const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, double skin);
  ~CompoundPairAlgorithm() override;

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, const btDispatcherInfo& info,
                        btManifoldResult* result) override;
  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return 1.0;
  }
  void getAllContactManifolds(btManifoldArray& manifolds) override;

  struct CreateFunc : public btCollisionAlgorithmCreateFunc {
    explicit CreateFunc(double skin_in_bullet_units) : skin(skin_in_bullet_units) {}
    btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                   const btCollisionObjectWrapper* body0,
                                                   const btCollisionObjectWrapper* body1) override;
    double skin;
  };

 private:
  struct PiecePair {
    int child0 = -1;
    int child1 = -1;
    btCollisionAlgorithm* algorithm = nullptr;  // while the pair's boxes overlap
    // The culling's last answer (collision_hooks.h) and the step it was made at (step_), whose
    // state snapshots_ holds while it is one of their last kSnapshots.
    CullAnswer cull;
    long culled_at = -1;
  };
  // The two bodies as the culling sees them at one step: body 1 in body 0's frame and back, each
  // one's velocity relative to the other in the other's frame (zero unless both are rigid
  // bodies, as the culling has them), and each one's turning speed.
  struct CullState {
    btTransform X_01;
    btTransform X_10;
    btVector3 v_01;
    btVector3 v_10;
    double turn0 = 0.0;
    double turn1 = 0.0;
  };
  // A step's state that culling answers were made from, and for the step `bounds_at` how far any
  // plane's depth less its limit can have moved since, per unit normal: for body 0's planes (body
  // 1's points moving in body 0's frame) and for body 1's.
  struct Snapshot {
    long step = -1;
    CullState state;
    long bounds_at = -1;
    double moved0 = 0.0;
    double moved1 = 0.0;
    double turned0 = 0.0;  // a step and a half of the change of each body's turning speed
    double turned1 = 0.0;
  };
  static constexpr int kSnapshots = 64;

  // Walks the two trees for the pairs whose boxes, body1's in body0's frame, come within the skin.
  void MakeList(const btCompoundShape& compound0, const btCompoundShape& compound1,
                const btTransform& X_01);
  // How far any point of body1 has moved in body0's frame since the list was made (a bound).
  double MovedSinceList(const btTransform& X_01) const;
  void Release(PiecePair& pair);
  void ReleaseAll();
  CullState StateNow(const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
                     const btTransform& X_01) const;
  // Whether the pair's remembered culling answer is still the answer (CullByPlanes's, bit for
  // bit): what has changed since cannot change it.
  bool CullHolds(const PiecePair& p, const btCollisionShape* shape0, const btCollisionShape* shape1,
                 const CullState& now);

  double skin_;
  std::vector<PiecePair> pairs_;
  btManifoldArray manifolds_;  // scratch
  bool listed_ = false;
  btTransform listed_X_01_;
  double radius0_ = 0.0;  // of body0's compound about its origin
  double radius1_ = 0.0;  // of body1's compound about its origin
  int revision0_ = -1;
  int revision1_ = -1;
  int layout0_ = -1;  // the compounds' user index 2: counts moves of their children
  int layout1_ = -1;
  long step_ = 0;  // processCollision's calls
  std::array<Snapshot, kSnapshots> snapshots_;
  double time_step_ = 0.0;  // the world's (CollisionSettings)
  bool remember_culling_ = true;
};

}  // namespace lama::physics
