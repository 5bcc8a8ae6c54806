#include "engine/constraints/placement.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/SVD>

namespace lama {
namespace {

constexpr double kTol = 1e-9;

struct AxisEquality {  // R * u == v
  Eigen::Vector3d u;
  Eigen::Vector3d v;
  const PlacementConstraint* source;
};
struct AxisPerpendicular {  // (R * u) . v == 0
  Eigen::Vector3d u;
  Eigen::Vector3d v;
  const PlacementConstraint* source;
};
struct PlaneEquation {  // n . (p + R * c) == d
  Eigen::Vector3d n;
  Eigen::Vector3d c;
  double d;
  const PlacementConstraint* source;
};

bool IsFace(const Feature& f) { return f.is_face(); }
bool IsSide(const Feature& f) { return f.shape == FeatureShape::kCylinderSide; }

PlacementResult Fail(const PlacementConstraint* c, std::string message) {
  PlacementResult r;
  r.ok = false;
  r.message = std::move(message);
  if (c != nullptr) r.where = c->loc;
  return r;
}

// Rotation about unit axis `a` by the smallest |phi| making (Rot(a, phi) * w) . v == 0.
std::optional<double> AngleToPerpendicular(const Eigen::Vector3d& a, const Eigen::Vector3d& w,
                                           const Eigen::Vector3d& v) {
  const Eigen::Vector3d w_par = a * a.dot(w);
  const Eigen::Vector3d w_perp = w - w_par;
  const Eigen::Vector3d w_cross = a.cross(w_perp);
  // f(phi) = A + B cos(phi) + C sin(phi)
  const double A = w_par.dot(v);
  const double B = w_perp.dot(v);
  const double C = w_cross.dot(v);
  const double amp = std::hypot(B, C);
  if (amp < kTol) {
    if (std::abs(A) < kTol) return 0.0;
    return std::nullopt;
  }
  if (std::abs(A) > amp + kTol) return std::nullopt;
  // B cos + C sin = amp cos(phi - psi), psi = atan2(C, B): cos(phi - psi) = -A / amp.
  const double psi = std::atan2(C, B);
  const double delta = std::acos(std::clamp(-A / amp, -1.0, 1.0));
  const double p1 = WrapAngle(psi + delta);
  const double p2 = WrapAngle(psi - delta);
  return std::abs(p1) <= std::abs(p2) ? p1 : p2;
}

}  // namespace

std::string ToString(PlacementRelation relation) {
  switch (relation) {
    case PlacementRelation::kAgainst:
      return "AGAINST";
    case PlacementRelation::kAligned:
      return "ALIGNED";
    case PlacementRelation::kAlignedPlus:
      return "ALIGNED+";
    case PlacementRelation::kAlignedMinus:
      return "ALIGNED-";
    case PlacementRelation::kFacingPlus:
      return "FACING+";
    case PlacementRelation::kFacingMinus:
      return "FACING-";
  }
  return "?";
}

bool PlacementRelationFromString(const std::string& n, PlacementRelation* out) {
  if (n == "AGAINST")
    *out = PlacementRelation::kAgainst;
  else if (n == "ALIGNED")
    *out = PlacementRelation::kAligned;
  else if (n == "ALIGNED+")
    *out = PlacementRelation::kAlignedPlus;
  else if (n == "ALIGNED-")
    *out = PlacementRelation::kAlignedMinus;
  else if (n == "FACING+")
    *out = PlacementRelation::kFacingPlus;
  else if (n == "FACING-")
    *out = PlacementRelation::kFacingMinus;
  else
    return false;
  return true;
}

PlacementResult SolvePlacement(const std::vector<PlacementConstraint>& constraints,
                               const RigidTransform& X_BO_hint) {
  std::vector<AxisEquality> equal;
  std::vector<AxisPerpendicular> perpendicular;
  std::vector<PlaneEquation> planes;
  std::vector<const PlacementConstraint*> overlaps;

  for (const PlacementConstraint& c : constraints) {
    const Eigen::Vector3d u = c.related.axis_C();  // in O
    const Eigen::Vector3d v = c.base.axis_C();     // in B
    const Eigen::Vector3d c_rel = c.related.X_CF.translation();
    const Eigen::Vector3d c_base = c.base.X_CF.translation();
    switch (c.relation) {
      case PlacementRelation::kAgainst:
        if (IsFace(c.related) && IsFace(c.base)) {
          equal.push_back({u, -v, &c});
          planes.push_back({v, c_rel, v.dot(c_base), &c});
          overlaps.push_back(&c);
        } else if (IsSide(c.related) && IsFace(c.base)) {
          perpendicular.push_back({u, v, &c});
          planes.push_back({v, c_rel, v.dot(c_base) + c.related.radius, &c});
          overlaps.push_back(&c);
        } else if (IsFace(c.related) && IsSide(c.base)) {
          perpendicular.push_back({u, v, &c});
          // The face's plane is a radius from the base cylinder's axis: the face normal points at
          // the axis. With the axis direction known only up to the face's rotation, this is
          // handled by the full constraint engine.
          return Fail(&c,
                      "AGAINST of a face with a cylinder's SIDE as the base is not supported "
                      "for placing; write it with the cylinder as the constrained object");
        } else {
          return Fail(&c, "AGAINST needs two faces, or a cylinder's SIDE and a face; got " +
                              std::string(ToString(c.related.kind)) + " and " +
                              std::string(ToString(c.base.kind)));
        }
        break;
      case PlacementRelation::kAligned:
      case PlacementRelation::kFacingPlus:
        equal.push_back({u, v, &c});
        break;
      case PlacementRelation::kFacingMinus:
        equal.push_back({u, -v, &c});
        break;
      case PlacementRelation::kAlignedPlus:
      case PlacementRelation::kAlignedMinus: {
        if (!IsFace(c.related) || !IsFace(c.base)) {
          return Fail(&c, ToString(c.relation) + " needs two faces");
        }
        const double sign = c.relation == PlacementRelation::kAlignedPlus ? 1.0 : -1.0;
        equal.push_back({u, sign * v, &c});
        planes.push_back({v, c_rel, v.dot(c_base), &c});
        break;
      }
    }
  }

  // --- Orientation: rows of the AT array (III.2.3), completed by the smallest rotation. ---
  Eigen::Matrix3d R = X_BO_hint.rotation();
  std::optional<Eigen::Vector3d> fixed_axis;  // after one equality: a rotation about it is free
  bool fully_fixed = false;
  for (const AxisEquality& e : equal) {
    const Eigen::Vector3d w = R * e.u;
    if (fully_fixed) {
      if ((w - e.v).norm() > 1e-7) {
        return Fail(e.source, "conflicts with the orientation the other constraints give");
      }
      continue;
    }
    if (!fixed_axis) {
      R = MinimalRotation(w, e.v) * R;
      fixed_axis = e.v.normalized();
      continue;
    }
    // Second axis: rotate about the fixed one; the angle between the pair must match.
    const Eigen::Vector3d a = *fixed_axis;
    if (std::abs(w.dot(a) - e.v.dot(a)) > 1e-7) {
      return Fail(e.source,
                  "conflicts with the orientation the other constraints give (the angle "
                  "between the constrained axes differs from that between the base axes)");
    }
    const Eigen::Vector3d w_perp = w - a * a.dot(w);
    const Eigen::Vector3d v_perp = e.v - a * a.dot(e.v);
    if (w_perp.norm() < 1e-9) continue;  // parallel to the fixed axis: nothing new
    const double phi = std::atan2(a.dot(w_perp.cross(v_perp)), w_perp.dot(v_perp));
    R = RotationAbout(a, phi) * R;
    fully_fixed = true;
  }
  for (const AxisPerpendicular& pc : perpendicular) {
    const Eigen::Vector3d w = R * pc.u;
    const Eigen::Vector3d v = pc.v.normalized();
    if (std::abs(w.dot(v)) < 1e-9) continue;
    if (fully_fixed) {
      return Fail(pc.source, "conflicts with the orientation the other constraints give");
    }
    if (fixed_axis) {
      std::optional<double> phi = AngleToPerpendicular(*fixed_axis, w, v);
      if (!phi) return Fail(pc.source, "conflicts with the orientation the other constraints give");
      R = RotationAbout(*fixed_axis, *phi) * R;
      fully_fixed = true;
    } else {
      Eigen::Vector3d target = w - v * v.dot(w);
      if (target.norm() < 1e-9) target = AnyPerpendicular(v);
      R = MinimalRotation(w, target.normalized()) * R;
      fixed_axis = v;  // rotations about v keep the perpendicularity
    }
  }
  R = RigidTransform::FromNearlyOrthonormal(R, Eigen::Vector3d::Zero()).rotation();

  // --- Position: constraint planes, then the point closest to the hint. ---
  Eigen::Vector3d p = X_BO_hint.translation();
  Eigen::Matrix3d null_projector = Eigen::Matrix3d::Identity();
  if (!planes.empty()) {
    Eigen::MatrixXd A(static_cast<Eigen::Index>(planes.size()), 3);
    Eigen::VectorXd b(static_cast<Eigen::Index>(planes.size()));
    for (std::size_t i = 0; i < planes.size(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      A.row(row) = planes[i].n.normalized().transpose();
      b(row) = (planes[i].d - planes[i].n.dot(R * planes[i].c)) / planes[i].n.norm();
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    svd.setThreshold(1e-9);
    p = p + svd.solve(b - A * p);
    for (std::size_t i = 0; i < planes.size(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      if (std::abs(A.row(row).dot(p) - b(row)) > 1e-7) {
        return Fail(planes[i].source,
                    "conflicts with the position the other constraints give (parallel "
                    "constraint planes at different distances)");
      }
    }
    // Directions left free by the planes.
    const Eigen::Index rank = svd.rank();
    const Eigen::Matrix3d V = svd.matrixV();
    null_projector.setZero();
    for (Eigen::Index k = rank; k < 3; ++k) null_projector += V.col(k) * V.col(k).transpose();
  }

  // --- Overlap (III.2.4): move within the free directions to the nearest overlapping position. ---
  for (const PlacementConstraint* c : overlaps) {
    // In the base face's frame F: the related feature's footprint must intersect the base face.
    const RigidTransform X_BF = c->base.X_CF;
    const RigidTransform X_FB = X_BF.inverse();
    const Eigen::Matrix3d R_FO = X_FB.rotation() * R;
    const Eigen::Vector3d center_F = X_FB * (p + R * c->related.X_CF.translation());
    // Half extents of the related footprint along F's x and y.
    Eigen::Vector2d foot = Eigen::Vector2d::Zero();
    const Eigen::Matrix3d R_FRel = R_FO * c->related.X_CF.rotation();
    if (c->related.shape == FeatureShape::kRectangle) {
      for (int k = 0; k < 2; ++k) {
        foot[k] = std::abs(R_FRel(k, 0)) * c->related.half_extents.x() +
                  std::abs(R_FRel(k, 1)) * c->related.half_extents.y();
      }
    } else if (c->related.shape == FeatureShape::kDisc) {
      foot.setConstant(c->related.radius);
    } else {  // cylinder side: its contact line along the axis
      for (int k = 0; k < 2; ++k) foot[k] = std::abs(R_FRel(k, 2)) * c->related.length / 2;
    }
    Eigen::Vector2d limit = foot;
    if (c->base.shape == FeatureShape::kRectangle)
      limit += c->base.half_extents;
    else
      limit += Eigen::Vector2d::Constant(c->base.radius);
    Eigen::Vector3d want_F = center_F;
    for (int k = 0; k < 2; ++k) want_F[k] = std::clamp(center_F[k], -limit[k], limit[k]);
    const Eigen::Vector3d move_B = null_projector * (X_BF.rotation() * (want_F - center_F));
    p += move_B;
    const Eigen::Vector3d after_F = X_FB * (p + R * c->related.X_CF.translation());
    if (std::abs(after_F.x()) > limit.x() + 1e-9 || std::abs(after_F.y()) > limit.y() + 1e-9) {
      return Fail(c,
                  "the two faces cannot overlap: the other constraints hold them apart "
                  "(AGAINST needs overlapping faces, thesis III.2.4)");
    }
  }

  PlacementResult result;
  result.ok = true;
  result.X_BO = RigidTransform(R, p);
  for (const PlacementConstraint& c : constraints) {
    if (!SatisfiesPlacement(c, result.X_BO, 1e-7)) {
      return Fail(&c, "cannot be met together with the other constraints");
    }
  }
  return result;
}

bool SatisfiesPlacement(const PlacementConstraint& c, const RigidTransform& X_BO, double tol) {
  const RigidTransform X_BFr = X_BO * c.related.X_CF;
  const Eigen::Vector3d u = X_BFr.rotation().col(2);
  const Eigen::Vector3d v = c.base.X_CF.rotation().col(2);
  const Eigen::Vector3d pr = X_BFr.translation();
  const Eigen::Vector3d pb = c.base.X_CF.translation();
  switch (c.relation) {
    case PlacementRelation::kAgainst:
      if (IsFace(c.related) && IsFace(c.base)) {
        return (u + v).norm() <= tol && std::abs(v.dot(pr - pb)) <= tol;
      }
      if (IsSide(c.related) && IsFace(c.base)) {
        return std::abs(u.dot(v)) <= tol && std::abs(v.dot(pr - pb) - c.related.radius) <= tol;
      }
      return false;
    case PlacementRelation::kAligned:
    case PlacementRelation::kFacingPlus:
      return (u - v).norm() <= tol;
    case PlacementRelation::kFacingMinus:
      return (u + v).norm() <= tol;
    case PlacementRelation::kAlignedPlus:
      return (u - v).norm() <= tol && std::abs(v.dot(pr - pb)) <= tol;
    case PlacementRelation::kAlignedMinus:
      return (u + v).norm() <= tol && std::abs(v.dot(pr - pb)) <= tol;
  }
  return false;
}

}  // namespace lama
