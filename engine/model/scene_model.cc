#include "engine/model/scene_model.h"

#include <fmt/format.h>

#include "engine/common/error.h"

namespace lama {

std::string Table::WhereOff(const std::string& part, const Eigen::Vector3d& p) const {
  if (p.z() >= 0.0 && std::abs(p.x()) <= size.x() / 2 && std::abs(p.y()) <= size.y() / 2) return "";
  return fmt::format(
      "{} starts at ({:.4g}, {:.4g}, {:.4g}) in, {} the table ({:g} x {:g} in, its top "
      "at z 0)",
      part, p.x(), p.y(), p.z(), p.z() < 0.0 ? "below the top of" : "off", size.x(), size.y());
}

std::string_view ToString(PlacementFrame frame) {
  switch (frame) {
    case PlacementFrame::kTable:
      return "TABLE";
    case PlacementFrame::kVise:
      return "VISE";
    case PlacementFrame::kHand:
      return "HAND";
  }
  return "?";
}

RigidTransform Vise::X_TV(double vry) const { return RigidTransform(RotationY(vry), pivot_T); }

RigidTransform Vise::X_V_jaw(int side, double vg) const {
  const double s = side > 0 ? 1.0 : -1.0;
  return RigidTransform(Eigen::Vector3d(-jaw_size.x() / 2, s * (vg / 2 + jaw_size.y() / 2), 0.0));
}

std::string SceneModel::PartNames() const {
  std::string known;
  for (const Part& p : parts) known += (known.empty() ? "" : ", ") + p.name;
  return known.empty() ? std::string("no parts") : known;
}

int SceneModel::FindPart(std::string_view upper_name) const {
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].HasName(upper_name)) return static_cast<int>(i);
  }
  return -1;
}

const Material* SceneModel::FindMaterial(std::string_view name) const {
  for (const Material& m : materials) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

double SceneModel::Density(std::string_view material) const {
  const Material* m = FindMaterial(material);
  LAMA_CHECK_MSG(m != nullptr, "unknown material " + std::string(material));
  return m->density_g_cm3;
}

double SceneModel::Friction(std::string_view a, std::string_view b) const {
  for (const FrictionPair& f : friction) {
    if ((f.a == a && f.b == b) || (f.a == b && f.b == a)) return f.mu;
  }
  return default_friction;
}

MassProperties SceneModel::PartMass(int index) const {
  return part(index).ComputeMass([this](const std::string& m) { return Density(m); });
}

const Placement* SceneModel::PlacementOf(int part_index) const {
  for (const Placement& p : placements) {
    if (p.part == part_index) return &p;
  }
  return nullptr;
}

}  // namespace lama
