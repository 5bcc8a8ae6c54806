#include "planner/feedback/insert_setup.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/common/error.h"
#include "engine/common/units.h"

namespace lama::feedback {

CylinderFeature ResolveCylinder(const SceneModel& scene, const spatial::ScenePoses& poses,
                                const sexpr::Node& ref, bool want_hole) {
  const char* what = want_hole ? "a cylinder-hole" : "a cylinder";
  if (!ref.IsList() || ref.size() < 1 || ref.size() > 2 || !ref[0].IsSymbol())
    throw InputError(ref.loc, fmt::format("expected [PART] or [PART COMPONENT] naming {}, got {}",
                                          what, ref.ToString()));
  CylinderFeature f;
  f.part = scene.FindPart(ref[0].text);
  if (f.part < 0) throw InputError(ref[0].loc, "no part named " + ref[0].text + " in the scene");
  const Part& part = scene.part(f.part);
  if (!poses.placed[static_cast<std::size_t>(f.part)])
    throw InputError(ref.loc, "part " + part.name + " is not placed in the scene");
  const PrimitiveType type = want_hole ? PrimitiveType::kCylinderHole : PrimitiveType::kCylinder;
  if (ref.size() == 2) {
    if (!ref[1].IsSymbol()) throw InputError(ref[1].loc, "expected a component name");
    f.component = part.FindComponent(ref[1].text);
    if (f.component < 0)
      throw InputError(ref[1].loc, "part " + part.name + " has no component " + ref[1].text);
    if (want_hole && part.component(f.component).primitive.type == PrimitiveType::kCylinder) {
      // [ROD SMALL-END] names the solid around the hole (Fig 1.8's PUSH-INTO): its hole.
      for (std::size_t c = 0; c < part.components.size(); ++c) {
        if (part.components[c].primitive.type == type && part.components[c].parent == f.component) {
          f.component = static_cast<int>(c);
          break;
        }
      }
    }
    if (part.component(f.component).primitive.type != type)
      throw InputError(ref[1].loc, fmt::format("{} {} is not {}", part.name, ref[1].text, what));
  } else {
    for (std::size_t c = 0; c < part.components.size(); ++c) {
      if (part.components[c].primitive.type == type) {
        f.component = static_cast<int>(c);
        break;
      }
    }
    if (f.component < 0)
      throw InputError(ref.loc,
                       fmt::format("part {} has no component that is {}", part.name, what));
  }
  const Component& comp = part.component(f.component);
  f.part_name = part.name;
  f.component_name = comp.name;
  f.radius = comp.primitive.radius;
  f.length = comp.primitive.length;
  f.X_WC = poses.X_WP[static_cast<std::size_t>(f.part)] * comp.X_PC;
  return f;
}

namespace {

double WrapAngle(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

}  // namespace

double PlacementToward(const SceneModel& scene, const spatial::ScenePoses& poses,
                       const Placement& pl, const Eigen::Vector3d& d_W) {
  // A held or clamped part is centered along its holder's closing direction (`across`); along its
  // other axis a clamped part keeps what the hand that placed it knew (`along`); elsewhere in the
  // plane its uncertainty is `position_radius`.
  if (pl.frame == PlacementFrame::kTable) return pl.uncertainty.position_radius;
  const Eigen::Matrix3d R = pl.frame == PlacementFrame::kHand
                                ? poses.X_WH.rotation()
                                : scene.vise->X_TV(poses.vise_angle).rotation();
  const Eigen::Vector3d closing = pl.frame == PlacementFrame::kHand ? R.col(0) : R.col(1);
  const Eigen::Vector3d other = pl.frame == PlacementFrame::kHand ? R.col(1) : R.col(0);
  return pl.uncertainty.Toward(closing, other, d_W);
}

InsertSetup ResolveInsert(const Scenario& scenario, const sexpr::Node& peg_ref,
                          const sexpr::Node& hole_ref) {
  const SceneModel& scene = scenario.scene;
  const spatial::ScenePoses poses = spatial::NominalScenePoses(scene);
  InsertSetup s;
  s.peg = ResolveCylinder(scene, poses, peg_ref, false);
  s.hole = ResolveCylinder(scene, poses, hole_ref, true);
  const Placement* peg_pl = scene.PlacementOf(s.peg.part);
  const Placement* hole_pl = scene.PlacementOf(s.hole.part);
  const bool peg_held = peg_pl->frame == PlacementFrame::kHand;
  const bool hole_held = hole_pl->frame == PlacementFrame::kHand;
  if (peg_held == hole_held)
    throw InputError(peg_ref.loc,
                     fmt::format("the hand must hold exactly one of {} and {} at the start of the "
                                 "operation (the scene places {} of them in HAND)",
                                 s.peg.part_name, s.hole.part_name, peg_held ? "both" : "neither"));
  s.hole_in_hand = hole_held;
  s.held_part = hole_held ? s.hole.part : s.peg.part;
  s.fixed_part = hole_held ? s.peg.part : s.hole.part;
  s.X_WH = poses.X_WH;
  s.radial_clearance = s.hole.radius - s.peg.radius;

  const CylinderFeature& fixed = s.fixed();
  const CylinderFeature& moving = s.moving();
  const Eigen::Vector3d axis_fixed = fixed.X_WC.rotation().col(2);
  const Eigen::Vector3d p_fixed = fixed.X_WC.translation();
  const Eigen::Vector3d p_moving = moving.X_WC.translation();
  // The fixed cylinder's end nearer the moving one is the mating face; R's x points into it.
  const double side = axis_fixed.dot(p_moving - p_fixed) >= 0 ? 1.0 : -1.0;
  s.p_W_face = p_fixed + side * 0.5 * fixed.length * axis_fixed;
  s.approach_W = -side * axis_fixed;
  if (std::abs(s.approach_W.z()) > 1e-6)
    throw InputError(peg_ref.loc,
                     "the fit's axis is not horizontal: the prototype's REFERENCE frames keep z "
                     "along T's z (V.4)");
  const double yaw = std::atan2(s.approach_W.y(), s.approach_W.x());
  const double quarter = std::round(yaw / (kPi / 2));
  if (std::abs(yaw - quarter * kPi / 2) > 1e-6)
    throw InputError(peg_ref.loc,
                     "the fit's axis is not along T's x or y: the prototype restricts REFERENCE "
                     "frames to multiples of pi/2 (V.1.3)");
  s.yaw = WrapAngle(quarter * kPi / 2);
  s.X_WR = RigidTransform(RotationZ(s.yaw), s.p_W_face);
  s.X_WLocal = RigidTransform(RotationZ(s.yaw), s.p_W_face + (s.X_WH.translation() - p_moving));
  s.p_R_start = s.X_WR.inverse() * p_moving;
  s.r_start = WrapAngle(scene.hand.angle - s.yaw);
  const Eigen::Vector3d axis_moving = moving.X_WC.rotation().col(2);
  s.moving_end = axis_moving.dot(s.p_W_face - p_moving) >= 0 ? 1 : -1;

  // V.2.1: the held object's uncertainty relative to the fixed one, the sum of the sources.
  const RobotModel& robot = scenario.robot;
  const PlacementUncertainty& u_peg = peg_pl->uncertainty;
  const PlacementUncertainty& u_hole = hole_pl->uncertainty;
  const double axis_xy = std::max(robot.axis(Axis::kX).accuracy, robot.axis(Axis::kY).accuracy);
  auto toward = [&](const Placement& pl, const Eigen::Vector3d& d_W) {
    return PlacementToward(scene, poses, pl, d_W);
  };
  const Eigen::Vector3d x_R = s.X_WR.rotation().col(0), y_R = s.X_WR.rotation().col(1);
  RelativeUncertainty& u = s.uncertainty;
  u.lateral = toward(*peg_pl, y_R) + toward(*hole_pl, y_R) + axis_xy;
  const double along = toward(*peg_pl, x_R) + toward(*hole_pl, x_R) + axis_xy;
  u.moving_along = toward(hole_held ? *hole_pl : *peg_pl, x_R);
  u.fixed_along = toward(hole_held ? *peg_pl : *hole_pl, x_R);
  if (std::abs(along - u.lateral) > 1e-12) u.approach = along;
  {
    const Placement& pf = hole_held ? *peg_pl : *hole_pl;
    const Eigen::Vector3d arm =
        s.p_W_face - poses.X_WP[static_cast<std::size_t>(fixed.part)].translation();
    u.fixed_swing = arm.head<2>().norm() * std::sin(pf.uncertainty.angle);
  }
  u.vertical = u_peg.z + u_hole.z + robot.axis(Axis::kZ).accuracy;
  u.angle = u_peg.angle + u_hole.angle + robot.axis(Axis::kRZ).accuracy;
  const std::string along_note =
      u.approach >= 0 ? fmt::format(
                            " across the fit ({:.4g} along it = {} {:.4g} + {} {:.4g} + axis "
                            "accuracy {:.4g})",
                            u.approach, s.peg.part_name, toward(*peg_pl, x_R), s.hole.part_name,
                            toward(*hole_pl, x_R), axis_xy)
                      : "";
  u.explanation = fmt::format(
      "lateral {:.4g} in{} = {} placement {:.4g} + {} placement {:.4g} + axis accuracy {:.4g}; "
      "vertical {:.4g} in = {:.4g} + {:.4g} + z accuracy {:.4g}; angle {:.4g} deg = {:.4g} + "
      "{:.4g} + rz accuracy {:.4g}",
      u.lateral, along_note, s.peg.part_name, toward(*peg_pl, y_R), s.hole.part_name,
      toward(*hole_pl, y_R), axis_xy, u.vertical, u_peg.z, u_hole.z, robot.axis(Axis::kZ).accuracy,
      ToDegrees(u.angle), ToDegrees(u_peg.angle), ToDegrees(u_hole.angle),
      ToDegrees(robot.axis(Axis::kRZ).accuracy));
  return s;
}

std::optional<SlidingResistance> HangingResistance(const Scenario& scenario, int part,
                                                   const CylinderFeature& pin) {
  const SceneModel& scene = scenario.scene;
  if (part < 0 || part == pin.part) return std::nullopt;
  const Placement* pl = scene.PlacementOf(part);
  if (pl == nullptr || pl->frame != PlacementFrame::kTable) return std::nullopt;
  const Eigen::Vector3d a = pin.X_WC.rotation().col(2);
  if (std::abs(a.z()) > 1e-6) return std::nullopt;
  const spatial::ScenePoses poses = spatial::NominalScenePoses(scene);
  const RigidTransform& X_WP = poses.X_WP[static_cast<std::size_t>(part)];
  const Part& p = scene.part(part);
  const Eigen::Vector3d c0 = pin.X_WC.translation();
  for (const Component& comp : p.components) {
    if (comp.primitive.type != PrimitiveType::kCylinderHole) continue;
    const RigidTransform X_WH = X_WP * comp.X_PC;
    const Eigen::Vector3d h = X_WH.rotation().col(2);
    const Eigen::Vector3d off = X_WH.translation() - c0;
    const double gap = comp.primitive.radius - pin.radius;
    if (gap < 0 || std::abs(std::abs(h.dot(a)) - 1) > 1e-6 ||
        (off - off.dot(a) * a).norm() > gap + 1e-6)
      continue;
    // The length the pin fills of the hole, along a.
    const double s = off.dot(a);
    const double lo = std::max(-0.5 * pin.length, s - 0.5 * comp.primitive.length);
    const double hi = std::min(0.5 * pin.length, s + 0.5 * comp.primitive.length);
    const double t = hi - lo;
    if (t <= 0) continue;
    const MassProperties mp = scene.PartMass(part);
    const double d = std::abs((X_WP * mp.com_P - c0).dot(a) - 0.5 * (lo + hi));
    const Part& pp = scene.part(pin.part);
    const double mu =
        scene.Friction(p.MaterialOf(comp), pp.MaterialOf(pp.component(pin.component)));
    const double w = mp.mass_kg * kStandardGravity;  // N
    SlidingResistance r;
    r.force_n = mu * w * (1 + 2 * d / t);
    r.explanation = fmt::format(
        "[{}] hangs on [{}] by its {} and nothing else holds it: it slides along under mu W "
        "(1 + 2 d / t) = {:.3g} x {:.3g} N x (1 + 2 x {:.4g} / {:.4g}) = {:.3g} N",
        p.name, pin.part_name, comp.name, mu, w, d, t, r.force_n);
    return r;
  }
  return std::nullopt;
}

std::optional<HangingTilt> TiltOnClampedPin(const SceneModel& scene, int part) {
  const Placement* pl = scene.PlacementOf(part);
  if (pl == nullptr || pl->frame != PlacementFrame::kTable) return std::nullopt;
  const spatial::ScenePoses poses = spatial::NominalScenePoses(scene);
  const RigidTransform& X_WP = poses.X_WP[static_cast<std::size_t>(part)];
  const Part& p = scene.part(part);
  for (int q = 0; q < static_cast<int>(scene.parts.size()); ++q) {
    const Placement* qpl = scene.PlacementOf(q);
    if (q == part || qpl == nullptr || qpl->frame != PlacementFrame::kVise) continue;
    const Part& pin_part = scene.part(q);
    for (const Component& pin : pin_part.components) {
      if (pin.primitive.type != PrimitiveType::kCylinder) continue;
      const RigidTransform X_WC = poses.X_WP[static_cast<std::size_t>(q)] * pin.X_PC;
      const Eigen::Vector3d a = X_WC.rotation().col(2);
      if (std::abs(a.z()) > 1e-6) continue;
      const Eigen::Vector3d c0 = X_WC.translation();
      for (int hi = 0; hi < static_cast<int>(p.components.size()); ++hi) {
        const Component& hole = p.component(hi);
        if (hole.primitive.type != PrimitiveType::kCylinderHole) continue;
        const RigidTransform X_WH = X_WP * hole.X_PC;
        const Eigen::Vector3d h = X_WH.rotation().col(2);
        const Eigen::Vector3d off = X_WH.translation() - c0;
        const double gap = hole.primitive.radius - pin.primitive.radius;
        if (gap <= 0 || std::abs(std::abs(h.dot(a)) - 1) > 1e-6 ||
            (off - off.dot(a) * a).norm() > gap + 1e-6)
          continue;
        // The bores: the hole's length less the cavities it crosses, which lie beyond a mouth on
        // its open side.
        std::vector<HoleMouth> mouths = InnerMouths(p, hi);
        std::sort(mouths.begin(), mouths.end(),
                  [](const HoleMouth& x, const HoleMouth& y) { return x.z < y.z; });
        std::vector<std::pair<double, double>> bores;
        double from = -0.5 * hole.primitive.length;
        bool in_bore = mouths.empty() || mouths.front().open > 0;
        for (const HoleMouth& m : mouths) {
          if (in_bore && m.open > 0) bores.emplace_back(from, m.z);
          from = m.z;
          in_bore = m.open < 0;
        }
        if (in_bore) bores.emplace_back(from, 0.5 * hole.primitive.length);
        // The length of the bores the pin fills, along a (hole z maps to s + sign z).
        const double s = off.dot(a);
        const double sign = h.dot(a) > 0 ? 1.0 : -1.0;
        double t = 0.0;
        for (const auto& [lo, up] : bores) {
          const double a0 =
              std::max(-0.5 * pin.primitive.length, s + std::min(sign * lo, sign * up));
          const double a1 =
              std::min(0.5 * pin.primitive.length, s + std::max(sign * lo, sign * up));
          if (a1 > a0) t += a1 - a0;
        }
        if (t <= 1e-9) continue;
        HangingTilt out;
        out.angle = 2 * gap / t;
        out.explanation = fmt::format(
            "[{}] hung on [{}] clamped in the vise by its {}, turned by 2 x clearance / bearing = "
            "2 x {:.4g} / {:.4g} = {:.4g} rad",
            p.name, pin_part.name, hole.name, gap, t, out.angle);
        return out;
      }
    }
  }
  return std::nullopt;
}

}  // namespace lama::feedback
