#include "engine/geometry/feature.h"

namespace lama {
namespace {

// Rotation whose columns are the feature axes (x_F, y_F, z_F) in C.
Eigen::Matrix3d Axes(const Eigen::Vector3d& x, const Eigen::Vector3d& y, const Eigen::Vector3d& z) {
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

}  // namespace

std::string_view ToString(FeatureKind kind) {
  switch (kind) {
    case FeatureKind::kTop:
      return "TOP";
    case FeatureKind::kBottom:
      return "BOTTOM";
    case FeatureKind::kFront:
      return "FRONT";
    case FeatureKind::kBack:
      return "BACK";
    case FeatureKind::kLeft:
      return "LEFT";
    case FeatureKind::kRight:
      return "RIGHT";
    case FeatureKind::kSide:
      return "SIDE";
    case FeatureKind::kCenter:
      return "CENTER";
  }
  return "?";
}

std::optional<FeatureKind> FeatureKindFromString(std::string_view n) {
  if (n == "TOP") return FeatureKind::kTop;
  if (n == "BOTTOM") return FeatureKind::kBottom;
  if (n == "FRONT") return FeatureKind::kFront;
  if (n == "BACK") return FeatureKind::kBack;
  if (n == "LEFT") return FeatureKind::kLeft;
  if (n == "RIGHT") return FeatureKind::kRight;
  if (n == "SIDE") return FeatureKind::kSide;
  if (n == "CENTER") return FeatureKind::kCenter;
  return std::nullopt;
}

std::vector<FeatureKind> FeatureKindsOf(PrimitiveType type) {
  if (IsCylindrical(type)) {
    return {FeatureKind::kTop, FeatureKind::kBottom, FeatureKind::kSide, FeatureKind::kCenter};
  }
  return {FeatureKind::kTop,  FeatureKind::kBottom, FeatureKind::kFront, FeatureKind::kBack,
          FeatureKind::kLeft, FeatureKind::kRight,  FeatureKind::kCenter};
}

std::optional<Feature> GetFeature(const Primitive& prim, FeatureKind kind) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d Y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d Z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d h = prim.HalfExtents();
  Feature f;
  f.kind = kind;
  if (kind == FeatureKind::kCenter) {
    f.shape = FeatureShape::kPoint;
    return f;
  }
  if (prim.is_cylindrical()) {
    switch (kind) {
      case FeatureKind::kTop:
        f.shape = FeatureShape::kDisc;
        f.radius = prim.radius;
        f.X_CF = RigidTransform(Axes(X, Y, Z), h.z() * Z);
        return f;
      case FeatureKind::kBottom:
        f.shape = FeatureShape::kDisc;
        f.radius = prim.radius;
        f.X_CF = RigidTransform(Axes(X, -Y, -Z), -h.z() * Z);
        return f;
      case FeatureKind::kSide:
        f.shape = FeatureShape::kCylinderSide;
        f.radius = prim.radius;
        f.length = prim.length;
        return f;
      default:
        return std::nullopt;
    }
  }
  f.shape = FeatureShape::kRectangle;
  switch (kind) {
    case FeatureKind::kTop:
      f.X_CF = RigidTransform(Axes(X, Y, Z), h.z() * Z);
      f.half_extents = {h.x(), h.y()};
      return f;
    case FeatureKind::kBottom:
      f.X_CF = RigidTransform(Axes(X, -Y, -Z), -h.z() * Z);
      f.half_extents = {h.x(), h.y()};
      return f;
    case FeatureKind::kFront:
      f.X_CF = RigidTransform(Axes(Y, Z, X), h.x() * X);
      f.half_extents = {h.y(), h.z()};
      return f;
    case FeatureKind::kBack:
      f.X_CF = RigidTransform(Axes(-Y, Z, -X), -h.x() * X);
      f.half_extents = {h.y(), h.z()};
      return f;
    case FeatureKind::kLeft:
      f.X_CF = RigidTransform(Axes(-X, Z, Y), h.y() * Y);
      f.half_extents = {h.x(), h.z()};
      return f;
    case FeatureKind::kRight:
      f.X_CF = RigidTransform(Axes(X, Z, -Y), -h.y() * Y);
      f.half_extents = {h.x(), h.z()};
      return f;
    default:
      return std::nullopt;
  }
}

}  // namespace lama
