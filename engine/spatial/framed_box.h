#pragma once
// A box aligned with a named frame: the thesis's path-frame cuboids (IV.7.1.1, Fig 4.17), grasp
// set volumes (IV.4) and contact ranges of displacements (V.2.2) are boxes in frames other than
// the world's.

#include <string>

#include "engine/spatial/convex_polyhedron.h"

namespace lama::spatial {

struct FramedBox {
  std::string frame;    // its name, for messages ("path", "LGSET", "T")
  RigidTransform X_WF;  // the frame in W
  Box3 box_F;           // aligned with and expressed in F

  bool Contains(const Eigen::Vector3d& p_W, double tolerance = 0.0) const {
    return box_F.Contains(X_WF.inverse() * p_W, tolerance);
  }
  ConvexPolyhedron Polyhedron() const { return ConvexPolyhedron::FromBox(box_F, X_WF); }
  double Volume() const { return box_F.Volume(); }
};

}  // namespace lama::spatial
