#include "engine/geometry/part.h"

#include <algorithm>

#include "engine/common/error.h"
#include "engine/common/units.h"

namespace lama {

bool Component::HasName(std::string_view upper_name) const {
  return name == upper_name ||
         std::find(aliases.begin(), aliases.end(), upper_name) != aliases.end();
}

bool Part::HasName(std::string_view upper_name) const {
  return name == upper_name ||
         std::find(aliases.begin(), aliases.end(), upper_name) != aliases.end();
}

int Part::FindComponent(std::string_view upper_name) const {
  for (std::size_t i = 0; i < components.size(); ++i) {
    if (components[i].HasName(upper_name)) return static_cast<int>(i);
  }
  return -1;
}

void Part::UpdatePoses() {
  for (std::size_t i = 0; i < components.size(); ++i) {
    Component& c = components[i];
    if (c.parent < 0) {
      c.X_PC = c.X_parent_C;
    } else {
      LAMA_CHECK_MSG(static_cast<std::size_t>(c.parent) < i, "components must be parent-first");
      c.X_PC = components[static_cast<std::size_t>(c.parent)].X_PC * c.X_parent_C;
    }
  }
}

std::optional<RigidTransform> Part::FeatureFrame(const FeatureRef& ref) const {
  const Component& c = component(ref.component);
  std::optional<Feature> f = GetFeature(c.primitive, ref.kind);
  if (!f) return std::nullopt;
  return c.X_PC * f->X_CF;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> Part::BoundingBox() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
  for (const Component& c : components) {
    if (c.primitive.is_hole()) continue;
    const Eigen::Vector3d h = c.primitive.HalfExtents();
    // Box of the rotated exact bounding box: |R| h.
    const Eigen::Vector3d extent = c.X_PC.rotation().cwiseAbs() * h;
    lo = lo.cwiseMin(c.X_PC.translation() - extent);
    hi = hi.cwiseMax(c.X_PC.translation() + extent);
  }
  return {lo, hi};
}

MassProperties PrimitiveMass(const Primitive& prim, double density_g_cm3) {
  MassProperties m;
  m.mass_kg = prim.Volume() * kCubicCmPerCubicInch * density_g_cm3 / 1000.0;
  const double M = m.mass_kg;
  if (prim.is_cylindrical()) {
    const double r2 = prim.radius * prim.radius;
    const double l2 = prim.length * prim.length;
    m.inertia_com_P.diagonal() << M * (3 * r2 + l2) / 12, M * (3 * r2 + l2) / 12, M * r2 / 2;
  } else {
    const Eigen::Vector3d s2 = prim.size.cwiseProduct(prim.size);
    m.inertia_com_P.diagonal() << M * (s2.y() + s2.z()) / 12, M * (s2.x() + s2.z()) / 12,
        M * (s2.x() + s2.y()) / 12;
  }
  return m;
}

void AccumulateMass(const MassProperties& piece, const RigidTransform& X_PC, double sign,
                    MassProperties* total) {
  // Inertia about P's origin of each body: R I R^T + m (|c|^2 I - c c^T); combine, then move the
  // total back to its center of mass.
  auto about_origin = [](const MassProperties& m, const Eigen::Matrix3d& R,
                         const Eigen::Vector3d& c) {
    return Eigen::Matrix3d(R * m.inertia_com_P * R.transpose() +
                           m.mass_kg *
                               (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose()));
  };
  const Eigen::Vector3d c_piece = X_PC * piece.com_P;
  const Eigen::Matrix3d I_total_O =
      about_origin(*total, Eigen::Matrix3d::Identity(), total->com_P) +
      sign * about_origin(piece, X_PC.rotation(), c_piece);
  const double mass = total->mass_kg + sign * piece.mass_kg;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  if (mass > 0) com = (total->mass_kg * total->com_P + sign * piece.mass_kg * c_piece) / mass;
  total->mass_kg = mass;
  total->com_P = com;
  total->inertia_com_P =
      I_total_O - mass * (com.squaredNorm() * Eigen::Matrix3d::Identity() - com * com.transpose());
}

}  // namespace lama
