#include "engine/physics/compound_pair_collision.h"

#include <BulletCollision/BroadphaseCollision/btDbvt.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btCompoundCompoundCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>

#include <algorithm>
#include <cmath>
#include <new>

#include "engine/physics/collision_hooks.h"
#include "engine/physics/shape_tag.h"

namespace lama::physics {
namespace {

// The largest distance of a point of `box` (min, max corners) from the origin.
double FarthestCorner(const btVector3& lo, const btVector3& hi) {
  double r2 = 0.0;
  for (int i = 0; i < 8; ++i) {
    const btVector3 c((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                      (i & 4) ? hi.z() : lo.z());
    r2 = std::max(r2, c.length2());
  }
  return std::sqrt(r2);
}

// Whether node b's box, carried into a's frame by X_ab, comes within `reach` of node a's.
bool Near(const btDbvtAabbMm& a, const btDbvtAabbMm& b, const btTransform& X_ab, double reach) {
  btVector3 lo;
  btVector3 hi;
  btTransformAabb(b.Mins(), b.Maxs(), 0.0, X_ab, lo, hi);
  const btVector3 d(reach, reach, reach);
  return Intersect(a, btDbvtAabbMm::FromMM(lo - d, hi + d));
}

const CollisionSettings* SettingsOf(const btCompoundShape& compound) {
  if (compound.getNumChildShapes() == 0) return nullptr;
  const ShapeTag* tag = TagOf(compound.getChildShape(0));
  return tag == nullptr ? nullptr : tag->settings;
}

}  // namespace

btCollisionAlgorithm* CompoundPairAlgorithm::CreateFunc::CreateCollisionAlgorithm(
    btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper* body0,
    const btCollisionObjectWrapper* body1) {
  // Not from the dispatcher's pool (sized for Bullet's own algorithms): the dispatcher frees
  // memory that is not from its pool with btAlignedFree.
  void* mem = btAlignedAlloc(sizeof(CompoundPairAlgorithm), 16);
  return new (mem) CompoundPairAlgorithm(ci, body0, body1, skin);
}

CompoundPairAlgorithm::CompoundPairAlgorithm(const btCollisionAlgorithmConstructionInfo& ci,
                                             const btCollisionObjectWrapper* body0,
                                             const btCollisionObjectWrapper* body1, double skin)
    : btActivatingCollisionAlgorithm(ci, body0, body1), skin_(skin) {}

CompoundPairAlgorithm::~CompoundPairAlgorithm() { ReleaseAll(); }

void CompoundPairAlgorithm::Release(PiecePair& pair) {
  if (pair.algorithm == nullptr) return;
  pair.algorithm->~btCollisionAlgorithm();
  m_dispatcher->freeCollisionAlgorithm(pair.algorithm);
  pair.algorithm = nullptr;
}

void CompoundPairAlgorithm::ReleaseAll() {
  for (PiecePair& p : pairs_) Release(p);
  pairs_.clear();
  listed_ = false;
}

void CompoundPairAlgorithm::getAllContactManifolds(btManifoldArray& manifolds) {
  for (const PiecePair& p : pairs_) {
    if (p.algorithm != nullptr) p.algorithm->getAllContactManifolds(manifolds);
  }
}

double CompoundPairAlgorithm::MovedSinceList(const btTransform& X_01) const {
  // A point p of body1 moved by (R - R0) p + (t - t0) in body0's frame; |(R - R0) p| is at most
  // the Frobenius norm of R - R0 times |p|.
  const btMatrix3x3& R = X_01.getBasis();
  const btMatrix3x3& R0 = listed_X_01_.getBasis();
  double f2 = 0.0;
  for (int i = 0; i < 3; ++i) f2 += (R[i] - R0[i]).length2();
  return (X_01.getOrigin() - listed_X_01_.getOrigin()).length() + std::sqrt(f2) * radius1_;
}

void CompoundPairAlgorithm::MakeList(const btCompoundShape& compound0,
                                     const btCompoundShape& compound1, const btTransform& X_01) {
  std::vector<PiecePair> old;
  old.swap(pairs_);
  const btDbvt* tree0 = compound0.getDynamicAabbTree();
  const btDbvt* tree1 = compound1.getDynamicAabbTree();
  if (tree0 != nullptr && tree1 != nullptr && tree0->m_root != nullptr &&
      tree1->m_root != nullptr) {
    // Bullet's walk (MycollideTT in btCompoundCompoundCollisionAlgorithm.cpp), with the skin.
    std::vector<btDbvt::sStkNN> stack;
    stack.emplace_back(tree0->m_root, tree1->m_root);
    while (!stack.empty()) {
      const btDbvt::sStkNN p = stack.back();
      stack.pop_back();
      if (!Near(p.a->volume, p.b->volume, X_01, skin_)) continue;
      if (p.a->isinternal() && p.b->isinternal()) {
        stack.emplace_back(p.a->childs[1], p.b->childs[1]);
        stack.emplace_back(p.a->childs[0], p.b->childs[1]);
        stack.emplace_back(p.a->childs[1], p.b->childs[0]);
        stack.emplace_back(p.a->childs[0], p.b->childs[0]);
      } else if (p.a->isinternal()) {
        stack.emplace_back(p.a->childs[1], p.b);
        stack.emplace_back(p.a->childs[0], p.b);
      } else if (p.b->isinternal()) {
        stack.emplace_back(p.a, p.b->childs[1]);
        stack.emplace_back(p.a, p.b->childs[0]);
      } else {
        pairs_.push_back(PiecePair{p.a->dataAsInt, p.b->dataAsInt, nullptr});
      }
    }
  } else {
    for (int i = 0; i < compound0.getNumChildShapes(); ++i) {
      for (int j = 0; j < compound1.getNumChildShapes(); ++j) {
        pairs_.push_back(PiecePair{i, j, nullptr});
      }
    }
  }
  // Pairs still listed keep their algorithms (and manifolds); the others are farther apart than
  // the boxes' growth, beyond any contact, so their manifolds could hold no point.
  auto key_less = [](const PiecePair& x, const PiecePair& y) {
    return x.child0 != y.child0 ? x.child0 < y.child0 : x.child1 < y.child1;
  };
  std::sort(old.begin(), old.end(), key_less);
  for (PiecePair& p : pairs_) {
    auto it = std::lower_bound(old.begin(), old.end(), p, key_less);
    if (it != old.end() && it->child0 == p.child0 && it->child1 == p.child1) {
      p.algorithm = it->algorithm;
      it->algorithm = nullptr;
    }
  }
  for (PiecePair& p : old) Release(p);
  btVector3 lo;
  btVector3 hi;
  compound1.getAabb(btTransform::getIdentity(), lo, hi);
  radius1_ = FarthestCorner(lo, hi);
  listed_X_01_ = X_01;
  listed_ = true;
  if (const CollisionSettings* cs = SettingsOf(compound0)) ++cs->pair_lists;
}

void CompoundPairAlgorithm::processCollision(const btCollisionObjectWrapper* body0,
                                             const btCollisionObjectWrapper* body1,
                                             const btDispatcherInfo& info,
                                             btManifoldResult* result) {
  const btCompoundShape& compound0 =
      *static_cast<const btCompoundShape*>(body0->getCollisionShape());
  const btCompoundShape& compound1 =
      *static_cast<const btCompoundShape*>(body1->getCollisionShape());
  if (compound0.getUpdateRevision() != revision0_ || compound1.getUpdateRevision() != revision1_) {
    ReleaseAll();
    revision0_ = compound0.getUpdateRevision();
    revision1_ = compound1.getUpdateRevision();
  }
  if (compound0.getUserIndex2() != layout0_ || compound1.getUserIndex2() != layout1_) {
    listed_ = false;  // a child moved in its compound (PhysicsWorld::SetBoxPose)
    layout0_ = compound0.getUserIndex2();
    layout1_ = compound1.getUserIndex2();
  }

  // As Bullet's: every manifold with points is refreshed (points that moved apart are dropped),
  // whether or not its pair is looked at this step.
  for (const PiecePair& p : pairs_) {
    if (p.algorithm == nullptr) continue;
    manifolds_.resize(0);
    p.algorithm->getAllContactManifolds(manifolds_);
    for (int m = 0; m < manifolds_.size(); ++m) {
      if (manifolds_[m]->getNumContacts() == 0) continue;
      result->setPersistentManifold(manifolds_[m]);
      result->refreshContactPoints();
      result->setPersistentManifold(nullptr);
    }
  }

  const btTransform& X_W0 = body0->getWorldTransform();
  const btTransform& X_W1 = body1->getWorldTransform();
  const btTransform X_01 = X_W0.inverseTimes(X_W1);
  if (!listed_ || MovedSinceList(X_01) > skin_) MakeList(compound0, compound1, X_01);

  const btCollisionObjectWrapper* saved0 = result->getBody0Wrap();
  const btCollisionObjectWrapper* saved1 = result->getBody1Wrap();
  const double threshold = result->m_closestPointDistanceThreshold;
  const btVector3 grow(threshold, threshold, threshold);
  for (PiecePair& p : pairs_) {
    const btCollisionShape* shape0 = compound0.getChildShape(p.child0);
    const btCollisionShape* shape1 = compound1.getChildShape(p.child1);
    const btTransform X_W0c = X_W0 * compound0.getChildTransform(p.child0);
    const btTransform X_W1c = X_W1 * compound1.getChildTransform(p.child1);
    btVector3 lo0;
    btVector3 hi0;
    btVector3 lo1;
    btVector3 hi1;
    shape0->getAabb(X_W0c, lo0, hi0);
    shape1->getAabb(X_W1c, lo1, hi1);
    if (!TestAabbAgainstAabb2(lo0 - grow, hi0 + grow, lo1, hi1)) {
      Release(p);
      continue;
    }
    // The world's culling (collision_hooks.h), the hook Bullet's compound pairs call when it is
    // installed, given the pieces' transforms made above.
    if (gCompoundCompoundChildShapePairCallback != nullptr &&
        !ShapesMayTouch(shape0, X_W0c, shape1, X_W1c)) {
      continue;
    }
    const btCollisionObjectWrapper wrap0(body0, shape0, body0->getCollisionObject(), X_W0c, -1,
                                         p.child0);
    const btCollisionObjectWrapper wrap1(body1, shape1, body1->getCollisionObject(), X_W1c, -1,
                                         p.child1);
    if (p.algorithm == nullptr) {
      p.algorithm =
          m_dispatcher->findAlgorithm(&wrap0, &wrap1, nullptr, BT_CONTACT_POINT_ALGORITHMS);
    }
    result->setBody0Wrap(&wrap0);
    result->setBody1Wrap(&wrap1);
    result->setShapeIdentifiersA(-1, p.child0);
    result->setShapeIdentifiersB(-1, p.child1);
    p.algorithm->processCollision(&wrap0, &wrap1, info, result);
    result->setBody0Wrap(saved0);
    result->setBody1Wrap(saved1);
  }
}

}  // namespace lama::physics
