#pragma once
// Internal to engine/physics (includes Bullet): the exact contact between a cylinder (a pin) and
// the face of a hole that bounds a convex piece (part_pieces.h), registered with the dispatcher for
// (cylinder, convex hull) pairs.
//
// Why: in the piston's 0.0005 in fits a pin inside a hole of n = 92 pieces is within the contact
// threshold of a dozen pieces at once, and Bullet's GJK for each pair was 60% of the step
// (measured: docs/physics.md). A pin nearly parallel to a hole's face and inside the hole touches
// that face along the generator of its side nearest the face, so the contact is exact and cheap:
// that line clipped to the face's polygon, with points at the two ends of the clipped segment,
// normal to the face. Anything else - a pin tilted more than exact_max_tilt, its tip on the hole's
// rim (landing), a pin outside the hole, or a line that leaves the face at a penetrating edge -
// goes to Bullet's GJK, which sees the same geometry (margins included), so the two agree where
// they meet.

#include <BulletCollision/CollisionDispatch/btActivatingCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionCreateFunc.h>
#include <btBulletDynamicsCommon.h>

class btConvexConvexAlgorithm;
class btConvexPenetrationDepthSolver;

namespace lama::physics {

class CylinderFaceAlgorithm : public btActivatingCollisionAlgorithm {
 public:
  CylinderFaceAlgorithm(const btCollisionAlgorithmConstructionInfo& ci,
                        const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1,
                        btConvexPenetrationDepthSolver* pd_solver, bool cylinder_is_body0);
  ~CylinderFaceAlgorithm() override;

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, const btDispatcherInfo& info,
                        btManifoldResult* result) override;
  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return 1.0;
  }
  void getAllContactManifolds(btManifoldArray& manifolds) override {
    if (manifold_ != nullptr) manifolds.push_back(manifold_);
  }

  struct CreateFunc : public btCollisionAlgorithmCreateFunc {
    explicit CreateFunc(btConvexPenetrationDepthSolver* pd, bool swapped) : pd_solver(pd) {
      m_swapped = swapped;
    }
    btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                   const btCollisionObjectWrapper* body0,
                                                   const btCollisionObjectWrapper* body1) override;
    btConvexPenetrationDepthSolver* pd_solver;
  };

 private:
  // Adds the exact contacts and returns true, or returns false to leave the pair to GJK.
  bool ExactContacts(const btCollisionObjectWrapper* cylinder,
                     const btCollisionObjectWrapper* piece, btManifoldResult* result);

  btPersistentManifold* manifold_ = nullptr;
  btConvexConvexAlgorithm* fallback_ = nullptr;
  bool cylinder_is_body0_ = true;
};

}  // namespace lama::physics
