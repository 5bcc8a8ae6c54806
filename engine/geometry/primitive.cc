#include "engine/geometry/primitive.h"

#include <cmath>

#include "engine/common/error.h"
#include "engine/common/units.h"

namespace lama {

std::string_view ToString(PrimitiveType type) {
  switch (type) {
    case PrimitiveType::kCuboid:
      return "cuboid";
    case PrimitiveType::kCylinder:
      return "cylinder";
    case PrimitiveType::kCuboidHole:
      return "cuboid-hole";
    case PrimitiveType::kCylinderHole:
      return "cylinder-hole";
  }
  return "?";
}

std::optional<PrimitiveType> PrimitiveTypeFromString(std::string_view name) {
  if (name == "cuboid") return PrimitiveType::kCuboid;
  if (name == "cylinder") return PrimitiveType::kCylinder;
  if (name == "cuboid-hole") return PrimitiveType::kCuboidHole;
  if (name == "cylinder-hole") return PrimitiveType::kCylinderHole;
  return std::nullopt;
}

Primitive Primitive::Cuboid(double x, double y, double z, bool hole) {
  Primitive p;
  p.type = hole ? PrimitiveType::kCuboidHole : PrimitiveType::kCuboid;
  p.size = {x, y, z};
  return p;
}

Primitive Primitive::Cylinder(double radius, double length, bool hole, int sides) {
  Primitive p;
  p.type = hole ? PrimitiveType::kCylinderHole : PrimitiveType::kCylinder;
  p.radius = radius;
  p.length = length;
  p.sides = sides;
  p.size = {2 * radius, 2 * radius, length};
  return p;
}

namespace {

// The volume a chamfer takes off one end: the ring between the cylinder and the cone frustum from
// radius r at c from the end to r - c at the end.
double ChamferRingVolume(const Primitive& p) {
  const double r = p.radius;
  const double c = p.chamfer;
  if (c <= 0) return 0.0;
  return kPi * c * r * r - kPi * (r * r * r - (r - c) * (r - c) * (r - c)) / 3;
}

}  // namespace

Eigen::Vector3d Primitive::HalfExtents() const {
  if (is_cylindrical()) return {radius, radius, length / 2};
  return size / 2;
}

double Primitive::Volume() const {
  if (is_cylindrical()) return kPi * radius * radius * length - 2 * ChamferRingVolume(*this);
  return size.x() * size.y() * size.z();
}

double Primitive::PolygonCircumradius() const {
  LAMA_CHECK(is_cylindrical());
  return radius / std::cos(kPi / sides);
}

std::vector<Eigen::Vector3d> Primitive::Vertices() const {
  std::vector<Eigen::Vector3d> out;
  if (!is_cylindrical()) {
    const Eigen::Vector3d h = size / 2;
    for (int i = 0; i < 8; ++i) {
      out.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                       (i & 4) ? h.z() : -h.z());
    }
    return out;
  }
  const double R = PolygonCircumradius();
  const double hz = length / 2;
  out.reserve(2 * static_cast<std::size_t>(sides));
  for (double z : {-hz, hz}) {
    for (int k = 0; k < sides; ++k) {
      // Vertices halfway between the face normals at 2*pi*k/n.
      const double theta = (2 * kPi * (k + 0.5)) / sides;
      out.emplace_back(R * std::cos(theta), R * std::sin(theta), z);
    }
  }
  return out;
}

std::vector<Plane> Primitive::FacePlanes() const {
  std::vector<Plane> out;
  const Eigen::Vector3d h = HalfExtents();
  if (!is_cylindrical()) {
    for (int axis = 0; axis < 3; ++axis) {
      for (double sign : {1.0, -1.0}) {
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        n[axis] = sign;
        out.push_back({n, h[axis]});
      }
    }
    return out;
  }
  const double apothem = PolygonCircumradius() * std::cos(kPi / sides);
  for (int k = 0; k < sides; ++k) {
    const double theta = (2 * kPi * k) / sides;
    out.push_back({Eigen::Vector3d(std::cos(theta), std::sin(theta), 0), apothem});
  }
  out.push_back({Eigen::Vector3d::UnitZ(), h.z()});
  out.push_back({-Eigen::Vector3d::UnitZ(), h.z()});
  return out;
}

bool Primitive::ContainsPoint(const Eigen::Vector3d& p, double tolerance) const {
  const Eigen::Vector3d h = HalfExtents();
  if (is_cylindrical()) {
    const double rho = std::hypot(p.x(), p.y());
    if (chamfer > 0 &&
        rho + std::abs(p.z()) > radius + h.z() - chamfer + tolerance * std::sqrt(2.0))
      return false;
    return std::abs(p.z()) <= h.z() + tolerance && rho <= radius + tolerance;
  }
  return (p.cwiseAbs() - h).maxCoeff() <= tolerance;
}

std::string Primitive::Validate() const {
  auto bad = [](double v) { return !std::isfinite(v) || v <= 0; };
  auto describe = [](double v) {
    if (std::isnan(v)) return std::string("NaN");
    if (std::isinf(v)) return std::string("infinite");
    if (v == 0) return std::string("zero");
    return std::string("negative");
  };
  if (is_cylindrical()) {
    if (bad(radius)) return "radius must be a positive finite length, got " + describe(radius);
    if (bad(length)) return "length must be a positive finite length, got " + describe(length);
    if (sides < 3 || sides > 4096) return "sides must be between 3 and 4096";
    if (!std::isfinite(chamfer) || chamfer < 0) return "chamfer must be a length of 0 or more";
    if (chamfer > 0 && type != PrimitiveType::kCylinder) return "only a cylinder takes a chamfer";
    if (chamfer >= radius) return "chamfer must be less than the radius";
    if (2 * chamfer >= length) return "chamfer must be less than half the length";
    if (!std::isfinite(mouth_chamfer) || mouth_chamfer < 0)
      return "mouth_chamfer must be a length of 0 or more";
    if (mouth_chamfer > 0 && type != PrimitiveType::kCylinderHole)
      return "only a cylinder-hole takes a mouth_chamfer";
    if (mouth_chamfer >= radius) return "mouth_chamfer must be less than the radius";
    return {};
  }
  const char* names[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (bad(size[i])) {
      return std::string("size ") + names[i] + " must be a positive finite length, got " +
             describe(size[i]);
    }
  }
  return {};
}

}  // namespace lama
