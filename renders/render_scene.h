#pragma once
// Everything the renderer draws that does not change while a scene runs, built once from the
// models: the parts' meshes (holes cut out, renders/part_mesh.h), the table with its grid, the
// vise's pedestal and jaws, the fixtures, the hand's wrist and fingers, and where the cameras point
// by default.

#include <optional>
#include <vector>

#include "engine/model/robot_model.h"
#include "engine/model/scene_model.h"
#include "renders/camera.h"
#include "renders/part_mesh.h"
#include "renders/snapshot.h"

namespace lama::render {

struct PartGeometry {
  Mesh mesh;  // in the part frame P
  bool has_holes = false;
  Eigen::Vector3d center_P = Eigen::Vector3d::Zero();  // center of the solids' bounding box
  double radius = 0.0;                                 // half the bounding box's diagonal (in)
  Color3 color{};
};

struct RenderScene {
  std::vector<PartGeometry> parts;  // by scene part index
  Mesh table;                       // in T, its top face at z = 0
  Mesh fixed;                       // in T: the vise's pedestal, the fixtures
  // The table's grid lines (1 in apart) in pieces at most 1 in long, as (x0, y0, x1, y1) on the
  // table top; the renderer widens each piece to about a pixel at its distance from the eye.
  std::vector<Eigen::Vector4d> grid_segments;
  std::optional<Vise> vise;
  Mesh jaw;  // one vise jaw, centered on its box (Vise::X_V_jaw places it)
  std::optional<HandModel> hand;
  Mesh wrist;   // in H
  Mesh finger;  // one finger, centered on its box (HandModel::X_H_finger places it)
  Framing framing;
};

// `robot` may be null: the hand is then not drawn. `cylinder_sides` >= 3.
RenderScene BuildRenderScene(const SceneModel& scene, const RobotModel* robot, int cylinder_sides);

}  // namespace lama::render
