#pragma once
// Contacts as the physics reports them: every manifold point of the last step, each side named by
// (body, component, feature), with its point, normal and impulse (thesis V.2.2: contacts are pairs
// of features). Bullet-free; inches, newtons, seconds, in the table frame T.

#include <Eigen/Core>
#include <tuple>

#include "engine/geometry/feature.h"

namespace lama::physics {

using BodyId = int;

// One side of a contact. For a part: `component` is the part's component (a hole, when the point
// lies on a hole's surface) and `feature` the feature of that component. For a body made of boxes
// (hand, vise, table, fixture): `component` is the box's index in the body.
struct SurfaceId {
  BodyId body = -1;
  int component = -1;
  FeatureKind feature = FeatureKind::kCenter;

  bool operator==(const SurfaceId& o) const {
    return body == o.body && component == o.component && feature == o.feature;
  }
  bool operator<(const SurfaceId& o) const {
    return std::tie(body, component, feature) < std::tie(o.body, o.component, o.feature);
  }
};

struct Contact {
  SurfaceId a;
  SurfaceId b;
  Eigen::Vector3d point_T = Eigen::Vector3d::Zero();    // on b (in)
  Eigen::Vector3d normal_T = Eigen::Vector3d::UnitZ();  // unit, on b, pointing towards a
  double distance_in = 0.0;                             // negative: penetration
  double normal_impulse_ns = 0.0;                       // pushing a and b apart in the last step
  Eigen::Vector3d impulse_on_a_ns = Eigen::Vector3d::Zero();  // normal + friction, on a (N s)
};

}  // namespace lama::physics
