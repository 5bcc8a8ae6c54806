#pragma once
// Exact membership in parts (true cylinders, not their prisms) for the spatial property tests.

#include <Eigen/Core>
#include <vector>

#include "engine/geometry/part.h"

namespace lama::spatial::testing {

// Whether p_W is in the true material of component `solid` of `part` at X_WP: inside that solid
// and inside none of the part's holes.
inline bool InTrueSolid(const Part& part, const RigidTransform& X_WP, int solid,
                        const Eigen::Vector3d& p_W) {
  const Component& c = part.component(solid);
  if (!c.primitive.ContainsPoint((X_WP * c.X_PC).inverse() * p_W)) return false;
  for (const Component& h : part.components) {
    if (h.primitive.is_hole() && h.primitive.ContainsPoint((X_WP * h.X_PC).inverse() * p_W)) {
      return false;
    }
  }
  return true;
}

// Indices of the part's solid components (in the order PartObject lists its solids).
inline std::vector<int> SolidComponents(const Part& part) {
  std::vector<int> out;
  for (std::size_t i = 0; i < part.components.size(); ++i) {
    if (!part.components[i].primitive.is_hole()) out.push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace lama::spatial::testing
