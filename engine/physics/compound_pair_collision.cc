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
        pairs_.push_back(PiecePair{p.a->dataAsInt, p.b->dataAsInt, nullptr, CullAnswer{}, -1});
      }
    }
  } else {
    for (int i = 0; i < compound0.getNumChildShapes(); ++i) {
      for (int j = 0; j < compound1.getNumChildShapes(); ++j) {
        pairs_.push_back(PiecePair{i, j, nullptr, CullAnswer{}, -1});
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
  compound0.getAabb(btTransform::getIdentity(), lo, hi);
  radius0_ = FarthestCorner(lo, hi);
  compound1.getAabb(btTransform::getIdentity(), lo, hi);
  radius1_ = FarthestCorner(lo, hi);
  listed_X_01_ = X_01;
  listed_ = true;
  if (const CollisionSettings* cs = SettingsOf(compound0)) {
    ++cs->pair_lists;
    time_step_ = cs->time_step;
    remember_culling_ = cs->remember_culling;
  }
}

CompoundPairAlgorithm::CullState CompoundPairAlgorithm::StateNow(
    const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
    const btTransform& X_01) const {
  CullState now;
  now.X_01 = X_01;
  now.X_10 = X_01.inverse();
  now.v_01 = btVector3(0, 0, 0);
  now.v_10 = btVector3(0, 0, 0);
  const btRigidBody* r0 = btRigidBody::upcast(body0->getCollisionObject());
  const btRigidBody* r1 = btRigidBody::upcast(body1->getCollisionObject());
  if (r0 != nullptr && r1 != nullptr) {
    // As the culling's own (collision_hooks.cc), for the bodies' frames.
    now.v_01 = body0->getWorldTransform().getBasis().transpose() *
               (r1->getLinearVelocity() - r0->getLinearVelocity());
    now.v_10 = body1->getWorldTransform().getBasis().transpose() *
               (r0->getLinearVelocity() - r1->getLinearVelocity());
    now.turn0 = r0->getAngularVelocity().length();
    now.turn1 = r1->getAngularVelocity().length();
  }
  return now;
}

bool CompoundPairAlgorithm::CullHolds(const PiecePair& p, const btCollisionShape* shape0,
                                      const btCollisionShape* shape1, const CullState& now) {
  if (!remember_culling_ || p.culled_at < 0) return false;
  Snapshot& snap = snapshots_[static_cast<std::size_t>(p.culled_at % kSnapshots)];
  if (snap.step != p.culled_at) return false;  // a later step's took its place
  if (snap.bounds_at != step_) {
    // A point p of body 1 moves in body 0's frame by (R - R0) p + (t - t0): at most |t - t0|
    // plus the Frobenius norm of R - R0 times |p|; a point of body 0 in body 1's frame likewise,
    // by X_10's change (the same norm: R^T - R0^T is (R - R0)^T). A plane's limit moves with the
    // closing speed along it, a step and a half of its change, and of the turning's. The pieces'
    // frames are fixed in their bodies', so their relative motion is the bodies'; what they are
    // worked out from differs from the pieces' own by rounding, far within the 1e-9 spared below.
    const CullState& then = snap.state;
    const btMatrix3x3& R = now.X_01.getBasis();
    const btMatrix3x3& R0 = then.X_01.getBasis();
    double f2 = 0.0;
    for (int i = 0; i < 3; ++i) f2 += (R[i] - R0[i]).length2();
    const double f = std::sqrt(f2);
    const double reach = 1.5 * time_step_;
    snap.moved0 = (now.X_01.getOrigin() - then.X_01.getOrigin()).length() + f * radius1_ +
                  reach * (now.v_01 - then.v_01).length();
    snap.moved1 = (now.X_10.getOrigin() - then.X_10.getOrigin()).length() + f * radius0_ +
                  reach * (now.v_10 - then.v_10).length();
    snap.turned0 = reach * std::abs(now.turn0 - then.turn0);
    snap.turned1 = reach * std::abs(now.turn1 - then.turn1);
    snap.bounds_at = step_;
  }
  // The limits' turning term: each body's turning speed times its radius (as the pieces' tags
  // have it). Depths and limits move along a plane's normal: times its length (unit, to
  // rounding).
  const ShapeTag& t0 = *TagOf(shape0);
  const ShapeTag& t1 = *TagOf(shape1);
  const double turned = snap.turned0 * t0.body_radius + snap.turned1 * t1.body_radius;
  const double bound0 = t0.plane_normal_length * (snap.moved0 + turned) * (1 + 1e-9) + 1e-9;
  const double bound1 = t1.plane_normal_length * (snap.moved1 + turned) * (1 + 1e-9) + 1e-9;
  const CullAnswer& c = p.cull;
  const bool holds = c.touch         ? bound0 < c.slack_a && bound1 < c.slack_b
                     : c.culled_by_a ? bound0 < c.slack_a
                                     : bound1 < c.slack_b;
  if (holds) ++TagOf(shape0)->settings->culling_remembered;
  return holds;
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
  ++step_;
  CullState now;  // made at the first pair that needs it
  bool have_now = false;
  auto state_now = [&]() -> const CullState& {
    if (!have_now) {
      now = StateNow(body0, body1, X_01);
      have_now = true;
    }
    return now;
  };
  const bool culling = gCompoundCompoundChildShapePairCallback != nullptr;
  for (PiecePair& p : pairs_) {
    const btCollisionShape* shape0 = compound0.getChildShape(p.child0);
    const btCollisionShape* shape1 = compound1.getChildShape(p.child1);
    // A pair with no algorithm that the culling turns away whatever its boxes say (one ignores
    // the other, or its remembered answer that it is culled holds) is passed over: the boxes'
    // test could only have sent it on to the culling, and failing it releases nothing.
    const CullStart kind = culling ? CullKind(shape0, shape1) : CullStart::kMayTouch;
    if (p.algorithm == nullptr) {
      if (kind == CullStart::kIgnored) continue;
      if (kind == CullStart::kPlanes && p.culled_at >= 0 && !p.cull.touch &&
          CullHolds(p, shape0, shape1, state_now()))
        continue;
    }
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
    // Its answer is remembered while it cannot have changed (CullHolds).
    if (kind != CullStart::kMayTouch) CountCulled(shape0);
    if (kind == CullStart::kIgnored) continue;
    if (kind == CullStart::kPlanes) {
      if (!CullHolds(p, shape0, shape1, state_now())) {
        p.cull = CullByPlanes(shape0, X_W0c, shape1, X_W1c);
        p.culled_at = step_;
        Snapshot& snap = snapshots_[static_cast<std::size_t>(step_ % kSnapshots)];
        if (snap.step != step_) {
          snap.step = step_;
          snap.state = now;
          snap.bounds_at = -1;
        }
      }
      if (!p.cull.touch) continue;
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
