#include "renders/render_scene.h"

#include <cmath>

#include "engine/common/error.h"
#include "renders/palette.h"

namespace lama::render {
namespace {

Color3 Scaled(const Color3& c, float k) { return {c[0] * k, c[1] * k, c[2] * k}; }

// An axis-aligned box in T that grows to hold points.
struct Bounds {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
  bool empty() const { return lo.x() > hi.x(); }
  void Add(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // The eight corners of the box of half extents h centered at X_TB's origin.
  void AddBox(const RigidTransform& X_TB, const Eigen::Vector3d& h) {
    for (int i = 0; i < 8; ++i) {
      Add(X_TB * Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                 (i & 4) ? h.z() : -h.z()));
    }
  }
  Eigen::Vector3d center() const { return (lo + hi) / 2; }
};

Bounds PartBounds(const Part& part, const RigidTransform& X_TP) {
  const auto [lo, hi] = part.BoundingBox();
  Bounds b;
  b.AddBox(X_TP * RigidTransform(Eigen::Vector3d((lo + hi) / 2)), (hi - lo) / 2);
  return b;
}

// The close-up's target when the snapshot has none: between a part held in the vise and a part
// held in the hand (where an insertion happens), else the held part, else the vise, else the
// parts' center.
Eigen::Vector3d DefaultFocus(const SceneModel& scene, const RenderSnapshot& s) {
  std::optional<Bounds> in_vise, in_hand;
  Bounds all;
  for (const Placement& pl : scene.placements) {
    const Bounds b =
        PartBounds(scene.part(pl.part), s.parts[static_cast<std::size_t>(pl.part)].X_TP);
    all.Add(b.lo);
    all.Add(b.hi);
    if (pl.frame == PlacementFrame::kVise && !in_vise) in_vise = b;
    if (pl.frame == PlacementFrame::kHand && !in_hand) in_hand = b;
  }
  if (in_vise && in_hand) {
    const Eigen::Vector3d c = in_vise->center();
    const Eigen::Vector3d nearest = c.cwiseMax(in_hand->lo).cwiseMin(in_hand->hi);
    return (c + nearest) / 2;
  }
  if (in_vise) return in_vise->center();
  if (in_hand) return in_hand->center();
  if (scene.vise) return scene.vise->pivot_T;
  return all.empty() ? Eigen::Vector3d::Zero() : all.center();
}

}  // namespace

RenderScene BuildRenderScene(const SceneModel& scene, const RobotModel* robot, int cylinder_sides) {
  LAMA_CHECK(cylinder_sides >= 3);
  RenderScene out;
  const RenderSnapshot initial = InitialSnapshot(scene, robot);
  Bounds interest;

  for (std::size_t i = 0; i < scene.parts.size(); ++i) {
    const Part& part = scene.parts[i];
    PartGeometry g;
    g.color = palette::PartColor(i);
    g.mesh = BuildPartMesh(part, cylinder_sides, {g.color, Scaled(g.color, palette::kHoleShade)});
    for (const Component& c : part.components) g.has_holes = g.has_holes || c.primitive.is_hole();
    const auto [lo, hi] = part.BoundingBox();
    g.center_P = (lo + hi) / 2;
    g.radius = (hi - lo).norm() / 2;
    if (initial.parts[i].present) {
      const Bounds b = PartBounds(part, initial.parts[i].X_TP);
      interest.Add(b.lo);
      interest.Add(b.hi);
    }
    out.parts.push_back(std::move(g));
  }

  // The table, its top face at T's z = 0, with a grid every inch.
  out.table = BuildBoxMesh(scene.table.size, scene.table.X_T_box(), palette::kTable);
  const double hx = scene.table.size.x() / 2, hy = scene.table.size.y() / 2;
  for (double x = std::ceil(-hx); x <= hx; x += 1) {
    for (double y = -hy; y < hy; y += 1) {
      out.grid_segments.emplace_back(x, y, x, std::min(y + 1, hy));
    }
  }
  for (double y = std::ceil(-hy); y <= hy; y += 1) {
    for (double x = -hx; x < hx; x += 1) {
      out.grid_segments.emplace_back(x, y, std::min(x + 1, hx), y);
    }
  }

  if (scene.vise) {
    const Vise& v = *scene.vise;
    out.vise = v;
    out.fixed.Append(
        BuildBoxMesh(v.pedestal_size, RigidTransform(v.pedestal_center_T), palette::kVisePedestal));
    out.jaw = BuildBoxMesh(v.jaw_size, RigidTransform(), palette::kViseJaw);
    interest.AddBox(RigidTransform(v.pedestal_center_T), v.pedestal_size / 2);
    for (int side : {-1, 1}) {
      interest.AddBox(v.X_TV(v.angle) * v.X_V_jaw(side, v.opening), v.jaw_size / 2);
    }
  }
  for (const Fixture& f : scene.fixtures) {
    out.fixed.Append(BuildBoxMesh(f.size, f.X_TF, palette::kFixture));
    interest.AddBox(f.X_TF, f.size / 2);
  }
  if (robot != nullptr) {
    const HandModel& h = robot->hand;
    out.hand = h;
    out.wrist = BuildBoxMesh(h.wrist_size, h.X_H_wrist(), palette::kWrist);
    out.finger = BuildBoxMesh(h.finger_size, RigidTransform(), palette::kFinger);
    const RigidTransform X_TH = HandPose(initial.axes);
    interest.AddBox(X_TH * h.X_H_wrist(), h.wrist_size / 2);
    interest.Add(X_TH.translation());
  }

  if (interest.empty()) {
    out.framing.center_T = Eigen::Vector3d::Zero();
    out.framing.radius = std::hypot(hx, hy);
  } else {
    out.framing.center_T = interest.center();
    out.framing.radius = std::max(0.5, (interest.hi - interest.lo).norm() / 2 * 1.05);
  }
  out.framing.default_focus_T = DefaultFocus(scene, initial);
  return out;
}

}  // namespace lama::render
