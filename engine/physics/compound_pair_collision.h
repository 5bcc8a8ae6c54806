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

#include <vector>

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
  };

  // Walks the two trees for the pairs whose boxes, body1's in body0's frame, come within the skin.
  void MakeList(const btCompoundShape& compound0, const btCompoundShape& compound1,
                const btTransform& X_01);
  // How far any point of body1 has moved in body0's frame since the list was made (a bound).
  double MovedSinceList(const btTransform& X_01) const;
  void Release(PiecePair& pair);
  void ReleaseAll();

  double skin_;
  std::vector<PiecePair> pairs_;
  btManifoldArray manifolds_;  // scratch
  bool listed_ = false;
  btTransform listed_X_01_;
  double radius1_ = 0.0;  // of body1's compound about its origin
  int revision0_ = -1;
  int revision1_ = -1;
  int layout0_ = -1;  // the compounds' user index 2: counts moves of their children
  int layout1_ = -1;
};

}  // namespace lama::physics
