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

#include <vector>

#include "engine/physics/shape_tag.h"

class btConvexConvexAlgorithm;
class btConvexPenetrationDepthSolver;

namespace lama::physics {

// The gap between convex shapes a and b along the unit `n_W` (pointing from b to a), margins
// included: how far a's lowest point along it lies beyond b's highest. No more than their distance
// (GJK's, which is that of two points of the shapes) for any axis; equal to it for the axis
// through their closest points; not positive when they overlap.
double SupportGap(const btConvexShape& a, const btTransform& X_WA, const btConvexShape& b,
                  const btTransform& X_WB, const btVector3& n_W);

// The hole faces of `piece` as the exact contact uses them (shape_tag.h).
std::vector<HoleFace> MakeHoleFaces(const CollisionPiece& piece);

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
  // Whether the pin and the piece are farther apart than the manifold's contact breaking
  // threshold, where GJK would add no point: shown by the axis that last separated them (kept in
  // the piece's frame), or by a GJK run for one when the manifold is empty.
  bool BeyondContact(const btCollisionObjectWrapper* cylinder,
                     const btCollisionObjectWrapper* piece);

  btPersistentManifold* manifold_ = nullptr;
  bool has_axis_ = false;
  btVector3 axis_C_{0, 0, 1};  // in the piece's frame
  btConvexConvexAlgorithm* fallback_ = nullptr;
  bool cylinder_is_body0_ = true;
};

}  // namespace lama::physics
