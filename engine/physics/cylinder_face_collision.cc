#include "engine/physics/cylinder_face_collision.h"

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>

#include "engine/physics/bullet_convert.h"
#include "engine/physics/chamfered_cylinder_shape.h"
#include "engine/physics/shape_tag.h"

namespace lama::physics {
namespace {

btVector3 Bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }

btVector3 PointVelocity(const btCollisionObject* object, const btVector3& p_W) {
  const btRigidBody* body = btRigidBody::upcast(object);
  if (body == nullptr) return btVector3(0, 0, 0);
  return body->getVelocityInLocalPoint(p_W - body->getCenterOfMassPosition());
}

}  // namespace

btCollisionAlgorithm* CylinderFaceAlgorithm::CreateFunc::CreateCollisionAlgorithm(
    btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper* body0,
    const btCollisionObjectWrapper* body1) {
  // Not from the dispatcher's pool, whose elements are sized for Bullet's own algorithms; the
  // dispatcher frees memory that is not from its pool with btAlignedFree.
  void* mem = btAlignedAlloc(sizeof(CylinderFaceAlgorithm), 16);
  return new (mem) CylinderFaceAlgorithm(ci, body0, body1, pd_solver, !m_swapped);
}

CylinderFaceAlgorithm::CylinderFaceAlgorithm(const btCollisionAlgorithmConstructionInfo& ci,
                                             const btCollisionObjectWrapper* body0,
                                             const btCollisionObjectWrapper* body1,
                                             btConvexPenetrationDepthSolver* pd_solver,
                                             bool cylinder_is_body0)
    : btActivatingCollisionAlgorithm(ci, body0, body1), cylinder_is_body0_(cylinder_is_body0) {
  manifold_ =
      m_dispatcher->getNewManifold(body0->getCollisionObject(), body1->getCollisionObject());
  void* mem = btAlignedAlloc(sizeof(btConvexConvexAlgorithm), 16);
  fallback_ = new (mem) btConvexConvexAlgorithm(manifold_, ci, body0, body1, pd_solver, 0, 3);
}

CylinderFaceAlgorithm::~CylinderFaceAlgorithm() {
  fallback_->~btConvexConvexAlgorithm();
  btAlignedFree(fallback_);
  if (manifold_ != nullptr) m_dispatcher->releaseManifold(manifold_);
}

void CylinderFaceAlgorithm::processCollision(const btCollisionObjectWrapper* body0,
                                             const btCollisionObjectWrapper* body1,
                                             const btDispatcherInfo& info,
                                             btManifoldResult* result) {
  result->setPersistentManifold(manifold_);
  const btCollisionObjectWrapper* cylinder = cylinder_is_body0_ ? body0 : body1;
  const btCollisionObjectWrapper* piece = cylinder_is_body0_ ? body1 : body0;
  const ShapeTag* tag = TagOf(piece->getCollisionShape());
  if (!ExactContacts(cylinder, piece, result)) {
    if (BeyondContact(cylinder, piece)) {
      // GJK would add nothing: the points the manifold has are refreshed as it would leave them.
      if (tag != nullptr && tag->settings != nullptr) ++tag->settings->separated_pairs;
      result->refreshContactPoints();
      return;
    }
    if (tag != nullptr && tag->settings != nullptr) ++tag->settings->gjk_pairs;
    fallback_->processCollision(body0, body1, info, result);
    result->refreshContactPoints();
  }
}

double SupportGap(const btConvexShape& a, const btTransform& X_WA, const btConvexShape& b,
                  const btTransform& X_WB, const btVector3& n_W) {
  const btVector3 a_low = X_WA * a.localGetSupportingVertex(X_WA.getBasis().transpose() * -n_W);
  const btVector3 b_high = X_WB * b.localGetSupportingVertex(X_WB.getBasis().transpose() * n_W);
  return n_W.dot(a_low - b_high);
}

bool CylinderFaceAlgorithm::BeyondContact(const btCollisionObjectWrapper* cylinder,
                                          const btCollisionObjectWrapper* piece) {
  // GJK's distance is that of two points of the shapes (margins included), so no less than the
  // gap along any axis; its point is added only when no farther than the breaking threshold. The
  // small excess covers rounding.
  const double limit = manifold_->getContactBreakingThreshold() * (1.0 + 1e-6);
  const auto* pin = static_cast<const btConvexShape*>(cylinder->getCollisionShape());
  const auto* hull = static_cast<const btConvexShape*>(piece->getCollisionShape());
  const btTransform& X_WY = cylinder->getWorldTransform();
  const btTransform& X_WC = piece->getWorldTransform();
  const btMatrix3x3& R_WC = X_WC.getBasis();
  if (has_axis_ && SupportGap(*pin, X_WY, *hull, X_WC, R_WC * axis_C_) > limit) return true;
  has_axis_ = false;
  // A pair with points is touching, or nearly: GJK's case, without a second run for an axis.
  if (manifold_->getNumContacts() > 0) return false;

  struct Closest : btDiscreteCollisionDetectorInterface::Result {
    bool found = false;
    btVector3 normal_W;  // from the piece to the pin
    void setShapeIdentifiersA(int, int) override {}
    void setShapeIdentifiersB(int, int) override {}
    void addContactPoint(const btVector3& normal_on_b, const btVector3&, btScalar) override {
      found = true;
      normal_W = normal_on_b;
    }
  } closest;
  btVoronoiSimplexSolver simplex;
  btGjkPairDetector gjk(pin, hull, &simplex, nullptr);
  btGjkPairDetector::ClosestPointInput input;
  input.m_transformA = X_WY;
  input.m_transformB = X_WC;
  input.m_maximumDistanceSquared = BT_LARGE_FLOAT;
  gjk.getClosestPoints(input, closest, nullptr);
  if (!closest.found || !(closest.normal_W.length2() > 0.5)) return false;
  const btVector3 n_W = closest.normal_W.normalized();
  if (!(SupportGap(*pin, X_WY, *hull, X_WC, n_W) > limit)) return false;
  has_axis_ = true;
  axis_C_ = R_WC.transpose() * n_W;
  return true;
}

std::vector<HoleFace> MakeHoleFaces(const CollisionPiece& piece) {
  std::vector<HoleFace> out;
  for (int fi : piece.hole_faces) {
    const PieceFace& face = piece.faces[static_cast<std::size_t>(fi)];
    HoleFace hf;
    hf.n_out = Bt(face.normal_C);
    hf.w = -face.offset * kUnitsPerInch;
    for (const Eigen::Vector3d& v : face.polygon_C) hf.polygon.push_back(Bt(v) * kUnitsPerInch);
    const std::size_t m = hf.polygon.size();
    btVector3 g(0, 0, 0);
    for (const btVector3& v : hf.polygon) g += v;
    const btVector3 centroid = g / static_cast<double>(m);  // to tell the edges' inward sides
    for (std::size_t i = 0; i < m; ++i) {
      const btVector3& vi = hf.polygon[i];
      const btVector3& vj = hf.polygon[(i + 1) % m];
      btVector3 inward = hf.n_out.cross(vj - vi);
      if (inward.dot(centroid - vi) < 0) inward = -inward;
      hf.inward.push_back(inward);
      hf.along.push_back((vj - vi).normalized());
    }
    out.push_back(std::move(hf));
  }
  return out;
}

bool CylinderFaceAlgorithm::ExactContacts(const btCollisionObjectWrapper* cylinder_wrap,
                                          const btCollisionObjectWrapper* piece_wrap,
                                          btManifoldResult* result) {
  const ShapeTag* tag = TagOf(piece_wrap->getCollisionShape());
  if (tag == nullptr || tag->piece == nullptr || tag->settings == nullptr) return false;
  const CollisionSettings& cs = *tag->settings;
  if (!cs.exact_enabled || tag->hole_faces.empty()) return false;

  // The pin: a Bullet cylinder, or a chamfered one (chamfered_cylinder_shape.h) whose side - the
  // generator's extent - ends c short of each end.
  const btCollisionShape* pin_shape = cylinder_wrap->getCollisionShape();
  int up = 2;
  double h = 0.0;       // the side's half extent
  double h_full = 0.0;  // the pin's
  double r = 0.0;
  if (pin_shape->getShapeType() == CYLINDER_SHAPE_PROXYTYPE) {
    const btCylinderShape* cyl = static_cast<const btCylinderShape*>(pin_shape);
    up = cyl->getUpAxis();
    h = cyl->getHalfExtentsWithMargin()[up];
    h_full = h;
    r = cyl->getRadius();
  } else {
    const ChamferedCylinderShapeZ* cyl = static_cast<const ChamferedCylinderShapeZ*>(pin_shape);
    h = cyl->half_length() - cyl->chamfer();
    h_full = cyl->half_length();
    r = cyl->radius();
  }
  const btTransform& X_WC =
      piece_wrap->getWorldTransform();  // the piece's frame is its component's
  const btTransform X_CY = X_WC.inverseTimes(cylinder_wrap->getWorldTransform());
  const btVector3 c = X_CY.getOrigin();
  const btVector3 a = X_CY.getBasis().getColumn(up);
  const double max_sin = std::sin(cs.exact_max_tilt);

  struct Point {
    btVector3 p_C;  // on the pin
    btVector3 u_C;  // from the hole into the material
    double gap;
  };
  Point points[8];
  int count = 0;
  bool any_face = false;
  // How far the pin's side goes on past the edges of slanted faces it is not clear of, and the
  // largest tilt of the pin to a bore face (as ua).
  double past_edge = std::numeric_limits<double>::infinity();
  double max_ua = 0.0;
  for (const HoleFace& face : tag->hole_faces) {
    const btVector3& n_out = face.n_out;  // out of the piece: into the hole
    const btVector3 u = -n_out;
    const double w = face.w;  // u . x on the face
    const double ua = u.dot(a);
    if (std::abs(ua) > max_sin) {
      if (std::abs(ua) >= std::cos(cs.exact_max_tilt)) continue;  // a blind hole's bottom
      // A face slanted to the pin (a mouth's chamfer, docs/scenes.md): the pin's tip on it is
      // GJK's case. The pin is clear of it when, where the pin spans the face along its axis,
      // its deepest point into the material is short of the face's plane by a margin.
      double p0 = std::numeric_limits<double>::infinity();
      double p1 = -p0;
      for (const btVector3& v : face.polygon) {
        const double p = a.dot(v) - a.dot(c);
        p0 = std::min(p0, p);
        p1 = std::max(p1, p);
      }
      const double s0 = std::max(-h_full, p0);
      const double s1 = std::min(h_full, p1);
      if (s0 <= s1) {
        const double deepest =
            std::max(u.dot(c + a * s0), u.dot(c + a * s1)) + r * (u - a * ua).length();
        if (w - deepest < 3.0 * cs.exact_threshold + cs.exact_edge_tolerance) {
          // Not clear. The pin goes deeper into the material along a where ua > 0, so its
          // deepest point over the face is at the face's end that way: the chamfer's edge with
          // the bore. Where the pin's side goes on past that edge into the bore, only the edge
          // can be touched, and it is also the edge of the piece's bore face, whose exact
          // contact holds the pin there (checked after the loop: the piece has one, and the
          // pin goes on far enough that its end's rim cannot be what touches). Otherwise the
          // pin's end is on the chamfer: GJK's case.
          const double beyond = ua > 0 ? h - p1 : h + p0;
          if (!(beyond > 10.0 * cs.exact_edge_tolerance)) return false;
          past_edge = std::min(past_edge, beyond);
        }
      }
      continue;
    }
    any_face = true;
    max_ua = std::max(max_ua, std::abs(ua));
    const btVector3 e = (u - a * ua).normalized();
    const btVector3 base = c + e * r;  // the generator nearest the face: L(t) = base + t a
    // Clip the generator to the face's polygon (its prism along the normal): to the edges along the
    // pin (the face's span around the hole) and to those across it (the hole's mouths).
    double l0 = -h;
    double l1 = h;
    double e0 = -std::numeric_limits<double>::infinity();
    double e1 = std::numeric_limits<double>::infinity();
    const std::size_t m = face.polygon.size();
    for (std::size_t i = 0; i < m; ++i) {
      const btVector3& vi = face.polygon[i];
      const btVector3& inward = face.inward[i];
      const bool along = std::abs(face.along[i].dot(a)) > 0.7;
      double& lo = along ? l0 : e0;
      double& hi = along ? l1 : e1;
      const double k = inward.dot(a);
      const double b = inward.dot(base - vi);
      if (std::abs(k) < 1e-15) {
        if (b < 0) hi = lo - 1;  // parallel to this edge and outside it
        continue;
      }
      const double t = -b / k;
      if (k > 0) {
        lo = std::max(lo, t);
      } else {
        hi = std::min(hi, t);
      }
    }
    auto gap_at = [&](double t) { return w - u.dot(base + a * t); };
    if (l1 < l0) {
      // The generator nearest this face lies beside it: in the hole, the pin is near another
      // piece's face. But a pin outside the hole, beside it (its tip on the end face around the
      // mouth), also has its generator beside most faces; it then crosses this face's plane
      // where it overlaps the hole's length, which no pin inside the hole can (the faces bound a
      // convex prism): the rim on the pin's end is GJK's case.
      const double s0 = std::max(-h, e0);
      const double s1 = std::min(h, e1);
      const double tip = e0 > h ? h : -h;
      if (s1 >= s0 ? std::min(gap_at(s0), gap_at(s1)) < -cs.exact_edge_tolerance
                   : gap_at(tip) < -cs.exact_edge_tolerance)
        return false;
      continue;
    }
    // The pin's axis must be well inside the hole, not beside the piece.
    auto axis_inside = [&](double t) { return w - u.dot(c + a * t) >= 0.5 * r; };
    const double t0 = std::max(l0, e0);
    const double t1 = std::min(l1, e1);
    if (t1 < t0) {
      // The pin has not reached the face along the hole: its end nearest the face is in the hole's
      // opening (nothing to touch here yet), or on its rim (GJK's case).
      const double tip = e0 > l1 ? l1 : l0;
      if (!axis_inside(tip) || gap_at(tip) < -cs.exact_edge_tolerance) return false;
      continue;
    }
    if (!axis_inside(t0) || !axis_inside(t1)) return false;
    // Where the generator leaves the face across a mouth while reaching past the face, the pin
    // presses on the mouth's edge. With its end well beyond the mouth that is its side on the edge
    // (a pin tilted in the hole, as in a two-point wedge): the generator's point at the mouth is
    // the deepest, and the face's normal is the contact's, so it stays exact. GJK there gave
    // normals along the pin for a pin drooping in a boss (measured on the piston's last push).
    // With its end near the mouth, its end's rim may be on the rim: a case for GJK.
    const double end_clear = 2.0 * r * std::abs(ua) + 10.0 * cs.exact_edge_tolerance;
    if (t0 > l0 && gap_at(t0) < -cs.exact_edge_tolerance && t0 - l0 < end_clear) return false;
    if (t1 < l1 && gap_at(t1) < -cs.exact_edge_tolerance && l1 - t1 < end_clear) return false;
    for (double t : {t0, t1}) {
      if (count < 8) points[count++] = Point{base + a * t, u, gap_at(t)};
    }
  }
  if (!any_face) return false;
  // The pin's end's rim reaches r |ua| along the bore from the end's centre (as end_clear above).
  if (past_edge < 2.0 * r * max_ua + 10.0 * cs.exact_edge_tolerance) return false;
  ++cs.exact_pairs;

  const btCollisionObject* cyl_object = cylinder_wrap->getCollisionObject();
  const btCollisionObject* piece_object = piece_wrap->getCollisionObject();
  double keep = 3.0 * cs.exact_threshold;
  for (int i = 0; i < count; ++i) {
    const Point& pt = points[i];
    const btVector3 p_W = X_WC * pt.p_C;
    const btVector3 u_W = X_WC.getBasis() * pt.u_C;
    const double approach =
        (PointVelocity(cyl_object, p_W) - PointVelocity(piece_object, p_W)).dot(u_W);
    const double threshold = cs.exact_threshold + 2.0 * std::max(0.0, approach) * cs.time_step;
    keep = std::max(keep, 3.0 * threshold);
    if (pt.gap >= threshold) continue;
    if (cylinder_is_body0_) {
      // B is the piece: its normal points at the pin, the point is on the face.
      result->addContactPoint(-u_W, p_W + u_W * pt.gap, pt.gap);
    } else {
      result->addContactPoint(u_W, p_W, pt.gap);
    }
  }
  result->refreshContactPoints();
  for (int i = manifold_->getNumContacts() - 1; i >= 0; --i) {
    if (manifold_->getContactPoint(i).getDistance() > keep) manifold_->removeContactPoint(i);
  }
  return true;
}

}  // namespace lama::physics
