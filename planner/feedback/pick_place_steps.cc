#include "planner/feedback/pick_place_steps.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "engine/common/error.h"
#include "engine/common/units.h"
#include "engine/constraints/goal.h"
#include "engine/spatial/contacts.h"
#include "engine/spatial/world.h"
#include "planner/feedback/insert_setup.h"
#include "planner/pickplace/path.h"
#include "planner/pickplace/pickplace.h"

namespace lama::feedback {
namespace {

std::string Num(double v) { return fmt::format("{:.4f}", std::abs(v) < 5e-5 ? 0.0 : v); }

double Yaw(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

double Wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

Placement* MutablePlacement(SceneModel* scene, int part) {
  for (Placement& p : scene->placements) {
    if (p.part == part) return &p;
  }
  return nullptr;
}

// The part named by OBJ: [PART] (or OBJ1:).
int StepPart(const SceneModel& scene, const AssemblyStep& step, const char* key = "OBJ") {
  const sexpr::Node* obj = step.Arg(key);
  if (obj == nullptr) throw InputError(step.loc, fmt::format("{} needs {}: [PART]", step.op, key));
  if (!obj->IsList() || obj->size() < 1 || !(*obj)[0].IsSymbol())
    throw InputError(obj->loc,
                     fmt::format("{}: expected [PART], got {}", step.op, obj->ToString()));
  const int part = scene.FindPart((*obj)[0].text);
  if (part < 0)
    throw InputError((*obj)[0].loc, "no part named " + (*obj)[0].text + " in the scene");
  if (scene.PlacementOf(part) == nullptr)
    throw InputError(obj->loc, "part " + scene.part(part).name + " is not placed in the scene");
  return part;
}

// Lowest and highest z of a part's solids at X_WP.
std::pair<double, double> ZExtent(const Part& part, const RigidTransform& X_WP) {
  double lo = 1e300, hi = -1e300;
  for (const Component& c : part.components) {
    if (c.primitive.is_hole()) continue;
    for (const Eigen::Vector3d& v : c.primitive.Vertices()) {
      const double z = (X_WP * c.X_PC * v).z();
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
  }
  return {lo, hi};
}

// The hand and what it holds at X_WH, as one object.
spatial::SpatialObject CarriedObject(const PlanState& s, const RobotModel& robot,
                                     const RigidTransform& X_WH) {
  spatial::SpatialObject hand = spatial::HandObject(robot.hand, X_WH, s.scene.hand.opening);
  if (s.held.part < 0) return hand;
  hand = spatial::MergeObjects(
      "HAND", hand,
      spatial::PartObject(s.scene.part(s.held.part), X_WH * s.held.X_HP, s.held.part));
  for (const auto& [part, X_HP] : s.held.carried)
    hand = spatial::MergeObjects("HAND", hand,
                                 spatial::PartObject(s.scene.part(part), X_WH * X_HP, part));
  return hand;
}

PlannedMotion BaseMotion(const AssemblyStep& step, const std::string& label, Axis axis) {
  PlannedMotion m;
  m.label = label;
  m.plan_step = step.form.ToString();
  m.plan_loc = step.loc;
  m.strategy_loc = step.loc;
  m.axis = axis;
  m.absolute = true;
  m.expected_termination = "POSITION";
  m.guard_parameter = "emergency-stop";
  return m;
}

// A MOVE of one axis that should touch nothing.
PlannedMotion Move(const AssemblyStep& step, const std::string& label, Axis axis, double from,
                   double to, const ErrorPolicy& policy, const std::string& why) {
  PlannedMotion m = BaseMotion(step, label, axis);
  m.start = from;
  m.amount = m.end = to;
  if (axis == Axis::kRZ) m.torque_arm_in = 0.5;  // the fingers' reach from the wrist's axis
  if (axis == Axis::kG || axis == Axis::kVG) m.unguarded = true;
  m.explain.push_back(why);
  m.questions.push_back(policy.TouchNothing(label));
  return m;
}

// A desired contact, unavoidable, that may begin anywhere in at +- u along the motion's axis.
PredictedContact DesiredContact(const FeatureName& moving, const FeatureName& world, double at,
                                double u) {
  PredictedContact c;
  c.moving = moving;
  c.world = world;
  c.axis_range = spatial::Interval(at - std::abs(u), at + std::abs(u));
  c.role = ContactRole::kDesired;
  c.unavoidable = true;
  return c;
}

// A MOVE that must end on the contact `c` (guarded by `guard`): (CONTACT? in its range), any
// other contact or none an ERROR.
PlannedMotion GuardedMove(const AssemblyStep& step, const std::string& label, Axis axis,
                          double from, double to, const std::string& guard,
                          const PredictedContact& c, const ErrorPolicy& policy,
                          const std::string& why) {
  PlannedMotion m = BaseMotion(step, label, axis);
  m.start = from;
  m.amount = m.end = to;
  m.guard_parameter = guard;
  m.must_contact = true;
  m.expected_termination = "FORCE";
  m.contacts.push_back(c);
  m.explain.push_back(why);
  ErrorQuestion q;
  q.motion = m.label;
  q.kind = "missed-contact";
  q.question =
      fmt::format("{} may end without its desired contact: ignore, fatal, or correct?", m.label);
  policy.Decide(&q, "");
  m.questions.push_back(q);
  return m;
}

// The top of everything in the world (the held part and `ignore` left out).
double WorldTop(const spatial::SpatialWorld& world) {
  double top = 0.0;
  for (const spatial::SpatialObject& o : world.objects()) {
    if (o.kind == spatial::ObjectKind::kTable) continue;
    const spatial::Box3 b = o.Bounds();
    if (!b.IsEmpty()) top = std::max(top, b.hi.z());
  }
  return top;
}

spatial::SpatialWorld StateWorld(const PlanState& s, std::vector<int> exclude) {
  spatial::ScenePoses poses = spatial::NominalScenePoses(s.scene);
  poses.X_WH = s.X_WH();
  spatial::WorldOptions wo;
  wo.exclude_parts = std::move(exclude);
  return spatial::BuildSceneWorld(s.scene, poses, wo);
}

void CheckSegment(const spatial::SpatialWorld& world, const spatial::SpatialObject& carried,
                  const Eigen::Vector3d& d, const std::string& label) {
  if (d.norm() < 1e-12) return;
  spatial::IntersectOptions io;
  std::vector<int> met;
  spatial::IntersectionStats stats;
  if (pickplace::SweepCollides(world, carried, d, io, &stats, &met)) {
    std::string names;
    for (int i : met) names += (names.empty() ? "" : ", ") + world.object(i).name;
    throw InfeasibleError(fmt::format("{}: the hand's swept volume meets {}", label, names));
  }
}

// Motions from nothing: the uncertainty a grasp leaves (V.2.1). Closing the fingers centers the
// part between them; along the finger faces and in height the placement's uncertainty and the
// axes' accuracy stay; the pads align a flat face or a lying cylinder's axis with them (the turn
// is then the wrist's accuracy), but a standing cylinder keeps its turn about its axis.
PlacementUncertainty GraspUncertainty(const Placement& pl, const RobotModel& robot,
                                      pickplace::GsetKind kind) {
  PlacementUncertainty u;
  const double xy = std::max(robot.axis(Axis::kX).accuracy, robot.axis(Axis::kY).accuracy);
  u.position_radius = pl.uncertainty.position_radius + xy;
  u.z = pl.uncertainty.z + robot.axis(Axis::kZ).accuracy;
  // Fingers on a lying cylinder's two end faces (LGSET[2]) do not turn it square against the
  // table's friction either (measured: a pin yawed 0.0285 rad on the table is held at 0.0244,
  // docs/physics.md), so it keeps its turn too.
  const bool keeps_turn =
      kind == pickplace::GsetKind::kPgset1 || kind == pickplace::GsetKind::kLgset2;
  u.angle = (keeps_turn ? pl.uncertainty.angle : 0.0) + robot.axis(Axis::kRZ).accuracy;
  u.across = robot.axis(Axis::kG).accuracy;  // the fingers center it between them
  return u;
}

// Where PLACE-IN-VISE puts a part: its longest cylinder's axis along V's x, clamped over the
// jaws' depth, its center on the jaws' mid-height, the rest sticking out along +x. `flip` turns
// it end for end.
std::optional<RigidTransform> VisePose(const PlanState& s, int part, bool flip, std::string* why) {
  const Part& p = s.scene.part(part);
  const Vise& v = *s.scene.vise;
  int best = -1;
  for (std::size_t c = 0; c < p.components.size(); ++c) {
    const Primitive& prim = p.components[c].primitive;
    if (prim.type != PrimitiveType::kCylinder) continue;
    if (best < 0 || prim.length > p.components[static_cast<std::size_t>(best)].primitive.length)
      best = static_cast<int>(c);
  }
  if (best < 0) return std::nullopt;
  const Component& c = p.components[static_cast<std::size_t>(best)];
  // The part's orientation now, turned about z so that the cylinder's axis lies along V's x.
  const RigidTransform X_WP = s.PartPose(part);
  const Eigen::Vector3d axis_W = X_WP.rotation() * c.X_PC.rotation().col(2);
  if (std::abs(axis_W.z()) > 1e-6) return std::nullopt;  // not horizontal in the hand
  const RigidTransform X_TV = v.X_TV(s.scene.vise ? v.angle : 0.0);
  const Eigen::Vector3d x_V = X_TV.rotation().col(0);
  double turn = Wrap(std::atan2(x_V.y(), x_V.x()) - std::atan2(axis_W.y(), axis_W.x()));
  if (flip) turn = Wrap(turn + kPi);
  const Eigen::Matrix3d R = RotationZ(turn) * X_WP.rotation();
  // The cylinder's +z end now points along +x_V (or -x_V): its center at V x = L/2 - depth.
  const double L = c.primitive.length;
  // Clamped over the jaws' whole depth and a margin beyond their back, so that a finger on the
  // far end (a lengthwise grasp) stays clear of the closed jaws by the uncertainty along the axis.
  const double margin = s.held.uncertainty.position_radius + 0.02;
  const double depth = v.jaw_size.x() + margin;
  const Eigen::Vector3d axis_new = R * c.X_PC.rotation().col(2);
  const double dir = axis_new.dot(x_V) >= 0 ? 1.0 : -1.0;
  // Put the component's center on V's x axis at L/2 - depth; the part frame follows.
  const Eigen::Vector3d p_W_comp = X_TV * Eigen::Vector3d(L / 2 - depth, 0, 0);
  const RigidTransform X_WP_new(R, p_W_comp - R * c.X_PC.translation());
  *why = fmt::format(
      "[{} {}] (length {:.4g}) along the vise's x, {:.4g} in from its end to the jaws' front "
      "(their "
      "depth and, behind them, the part's uncertainty in the hand + 0.02) and {:.4g} sticking out, "
      "its {} end out; turned "
      "{:.4g} deg about z",
      p.name, c.name, L, depth, L - depth, dir > 0 ? "TOP" : "BOTTOM", ToDegrees(turn) + 0.0);
  return X_WP_new;
}

// After closing on a part `width` wide: an ERROR unless the reading is within `tol` of it.
std::string WidthCheck(const char* reading, double width, double tol, const std::string& label,
                       const char* who) {
  return fmt::format(
      "(COND ((< (GETMF '{0}) {1}) (ERROR \"{3}: {4} closed on nothing\" (GETMF '{0})))\n"
      "      ((> (GETMF '{0}) {2}) (ERROR \"{3}: {4} stopped short of the part\" (GETMF '{0}))))",
      reading, Num(width - tol), Num(width + tol), label, who);
}

std::string Describe(const pickplace::GraspChoice& c, const Part& part) {
  return fmt::format("{} of {} ({}), opening {:.4g} in: {}", ToString(c.gset.gset.kind),
                     c.gset.gset.component_name, part.name, c.opening, c.why);
}

}  // namespace

RigidTransform PlanState::X_WH() const {
  return RigidTransform(RotationZ(scene.hand.angle), scene.hand.position_T);
}

void PlanState::SetHand(const RigidTransform& X_WH, double opening) {
  scene.hand.position_T = X_WH.translation();
  scene.hand.angle = Yaw(X_WH.rotation());
  scene.hand.opening = opening;
  scene.hand.given = true;
  // The held part and what it carries go with the hand: their placements follow it, so that the
  // scene's poses are where they are now.
  std::vector<std::pair<int, RigidTransform>> load = held.carried;
  if (held.part >= 0) load.emplace_back(held.part, held.X_HP);
  for (const auto& [part, X_HP] : load) {
    Placement* pl = MutablePlacement(&scene, part);
    if (pl->frame == PlacementFrame::kHand) continue;  // already in the hand's frame
    pl->frame = PlacementFrame::kTable;
    pl->X_FP = X_WH * X_HP;
  }
}

std::vector<int> PlanState::Joined(int part) const {
  std::vector<int> out;
  std::vector<int> frontier = {part};
  while (!frontier.empty()) {
    const int p = frontier.back();
    frontier.pop_back();
    for (const Fit& f : fits) {
      for (const int q : {f.moving == p ? f.fixed : -1, f.fixed == p ? f.moving : -1}) {
        if (q < 0 || q == part || std::find(out.begin(), out.end(), q) != out.end()) continue;
        out.push_back(q);
        frontier.push_back(q);
      }
    }
  }
  return out;
}

RigidTransform PlanState::PartPose(int part) const {
  spatial::ScenePoses poses = spatial::NominalScenePoses(scene);
  return poses.X_WP.at(static_cast<std::size_t>(part));
}

std::vector<int> PartsOnTable(const PlanState& state, bool held_too) {
  constexpr double kOnTable = 1e-3;  // in: nominal poses put a part on the table exactly
  std::vector<int> load;
  if (state.held.part >= 0) load.push_back(state.held.part);
  for (const auto& [q, X_HQ] : state.held.carried) load.push_back(q);
  const spatial::ScenePoses poses = spatial::NominalScenePoses(state.scene);
  std::vector<int> out;
  for (std::size_t p = 0; p < state.scene.parts.size(); ++p) {
    const int part = static_cast<int>(p);
    if (!poses.placed[p]) continue;
    if (!held_too && std::find(load.begin(), load.end(), part) != load.end()) continue;
    if (std::abs(ZExtent(state.scene.parts[p], poses.X_WP[p]).first) < kOnTable)
      out.push_back(part);
  }
  return out;
}

std::vector<int> PartsReachingFixtures(const PlanState& state) {
  std::vector<int> out;
  const SceneModel& scene = state.scene;
  std::vector<spatial::Box3> fixtures;
  for (const Fixture& f : scene.fixtures) {
    fixtures.push_back(
        spatial::BoxObject(f.name, spatial::ObjectKind::kFixture, f.size, f.X_TF).Bounds());
  }
  if (fixtures.empty()) return out;
  const spatial::ScenePoses poses = spatial::NominalScenePoses(scene);
  for (const int p : PartsOnTable(state, false)) {
    const Placement* pl = scene.PlacementOf(p);
    if (pl == nullptr) continue;
    const RigidTransform& X_WP = poses.X_WP[static_cast<std::size_t>(p)];
    bool reaches = false;
    for (const spatial::Solid& s : spatial::PartObject(scene.part(p), X_WP, p).solids) {
      double arm = 0.0;  // the farthest corner from the part's origin, in xy
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector2d corner((c & 1) ? s.aabb_W.hi.x() : s.aabb_W.lo.x(),
                                     (c & 2) ? s.aabb_W.hi.y() : s.aabb_W.lo.y());
        arm = std::max(arm, (corner - X_WP.translation().head<2>()).norm());
      }
      const double r = pl->uncertainty.position_radius + arm * std::sin(pl->uncertainty.angle);
      const Eigen::Vector3d grow(r, r, pl->uncertainty.z);
      const spatial::Box3 grown(s.aabb_W.lo - grow, s.aabb_W.hi + grow);
      for (const spatial::Box3& fb : fixtures) reaches = reaches || grown.OverlapsInterior(fb);
    }
    if (reaches) out.push_back(p);
  }
  return out;
}

std::vector<int> PartsSwingingOntoHand(const PlanState& state, const HandModel& hand) {
  constexpr double kSwingTolerance = 0.05;  // rad: the sweep's refinement
  std::vector<int> out;
  if (state.held.part < 0) return out;
  std::vector<int> load = state.Joined(state.held.part);
  load.push_back(state.held.part);
  const auto in_load = [&](int q) { return std::find(load.begin(), load.end(), q) != load.end(); };
  const spatial::ScenePoses poses = spatial::NominalScenePoses(state.scene);
  const auto object = [&](int q) {
    return spatial::PartObject(state.scene.part(q), poses.X_WP[static_cast<std::size_t>(q)], q);
  };
  for (const Fit& f : state.fits) {
    for (const auto& [part, on] : {std::pair{f.moving, f.fixed}, std::pair{f.fixed, f.moving}}) {
      if (part == state.held.part || part == state.clamped || !in_load(part) ||
          std::find(out.begin(), out.end(), part) != out.end())
        continue;
      // What it may meet: the hand and the rest of the load, but not the part it turns on.
      std::vector<spatial::SpatialObject> objects = {
          spatial::HandObject(hand, state.X_WH(), state.scene.hand.opening)};
      for (const int q : load) {
        if (q != part && q != on) objects.push_back(object(q));
      }
      const spatial::SpatialWorld world(std::move(objects));
      const RigidTransform X_WF = poses.X_WP[static_cast<std::size_t>(f.fixed)];
      const Eigen::Vector3d u_W = X_WF.rotation() * f.axis_F;
      const RigidTransform X_WA(
          Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), u_W).toRotationMatrix(),
          X_WF * f.point_F);
      // Up to a quarter turn either way (down from upright, or up from hanging, to level).
      const spatial::SpatialObject swinging = object(part);
      for (const double angle : {kPi / 2, -kPi / 2}) {
        const spatial::ContactHistory h =
            spatial::RotationContacts(world, swinging, X_WA, angle, {}, kSwingTolerance);
        // The first thing the swing meets. Contacts from the start on are not met by it: the
        // faces it turns against (a rod's end on the bosses it sits between) or, the stage
        // being conservative, solids whose holes the part is in.
        double first = kPi, to_hand = kPi;
        for (const spatial::PotentialContact& c : h.contacts) {
          if (c.travel.IsEmpty() || c.travel.Hull().lo <= kSwingTolerance) continue;
          first = std::min(first, c.travel.Hull().lo);
          if (world.object(c.world.object).name == "HAND")
            to_hand = std::min(to_hand, c.travel.Hull().lo);
        }
        const bool hand_first = to_hand < kPi && to_hand <= first + kSwingTolerance;
        if (hand_first) {
          out.push_back(part);
          break;
        }
      }
    }
  }
  return out;
}

PlanState InitialPlanState(const Scenario& scenario) {
  PlanState s;
  s.scene = scenario.scene;
  if (!s.scene.hand.given) {
    const RobotModel& r = scenario.robot;
    s.scene.hand.position_T =
        Eigen::Vector3d(r.axis(Axis::kX).home, r.axis(Axis::kY).home, r.axis(Axis::kZ).home);
    s.scene.hand.angle = r.axis(Axis::kRZ).home;
    s.scene.hand.opening = r.axis(Axis::kG).home;
    s.scene.hand.given = true;
  }
  for (const Placement& p : s.scene.placements) {
    if (p.frame == PlacementFrame::kHand) {
      s.held.part = p.part;
      s.held.X_HP = p.X_FP;
      s.held.uncertainty = p.uncertainty;
      s.held.gset = "as the scene places it";
    }
    if (p.frame == PlacementFrame::kVise && s.scene.vise) s.clamped = p.part;
  }
  return s;
}

Scenario ScenarioAt(const Scenario& scenario, const PlanState& state) {
  Scenario out = scenario;
  out.scene = state.scene;
  if (state.held.part >= 0) {
    Placement* pl = MutablePlacement(&out.scene, state.held.part);
    pl->frame = PlacementFrame::kHand;
    pl->X_FP = state.held.X_HP;
    pl->uncertainty = state.held.uncertainty;
  }
  return out;
}

std::vector<PlannedMotion> Transfer(PlanState* state, const Scenario& scenario,
                                    const AssemblyStep& step, const RigidTransform& X_WH_goal,
                                    const std::string& label, const ErrorPolicy& policy,
                                    int ignore_part) {
  const RobotModel& robot = scenario.robot;
  std::vector<int> exclude;
  if (state->held.part >= 0) exclude.push_back(state->held.part);
  for (const auto& [part, X_HP] : state->held.carried) exclude.push_back(part);
  if (ignore_part >= 0) exclude.push_back(ignore_part);
  const spatial::SpatialWorld world = StateWorld(*state, exclude);
  const RigidTransform X0 = state->X_WH();
  const Eigen::Vector3d p0 = X0.translation();
  const Eigen::Vector3d p1 = X_WH_goal.translation();
  const double a1 = Yaw(X_WH_goal.rotation());
  // How far the load hangs below the finger tips.
  double below = 0.0;
  if (state->held.part >= 0) {
    const auto [lo, hi] = ZExtent(state->scene.part(state->held.part), state->held.X_HP);
    below = std::max(0.0, -lo);
    for (const auto& [part, X_HP] : state->held.carried)
      below = std::max(below, -ZExtent(state->scene.part(part), X_HP).first);
  }
  const double clearance = 0.1 + robot.axis(Axis::kZ).accuracy;
  const double top = WorldTop(world);
  const double z_travel = std::max({p0.z(), p1.z(), top + below + clearance});
  if (z_travel > robot.axis(Axis::kZ).max)
    throw InfeasibleError(fmt::format(
        "{}: {}: rising above everything ({:.4g} in, the top of the world {:.4g} + the load "
        "below the finger tips {:.4g} + {:.4g}) exceeds z's travel {:.4g}",
        step.loc.ToString(), label, z_travel, top, below, clearance, robot.axis(Axis::kZ).max));
  std::vector<PlannedMotion> out;
  RigidTransform X = X0;
  auto go = [&](Axis axis, double to, const std::string& what, const std::string& why) {
    const double from = axis == Axis::kX   ? X.translation().x()
                        : axis == Axis::kY ? X.translation().y()
                        : axis == Axis::kZ ? X.translation().z()
                                           : Yaw(X.rotation());
    if (std::abs(to - from) < 1e-9) return;
    RigidTransform next = X;
    if (axis == Axis::kRZ) {
      next = RigidTransform(RotationZ(to), X.translation());
    } else {
      Eigen::Vector3d p = X.translation();
      p[axis == Axis::kX ? 0 : axis == Axis::kY ? 1 : 2] = to;
      next = RigidTransform(X.rotation(), p);
      CheckSegment(world, CarriedObject(*state, robot, X), p - X.translation(),
                   step.loc.ToString() + ": " + label + "/" + what);
    }
    out.push_back(Move(step, label + "/" + what, axis, from, to, policy, why));
    X = next;
  };
  go(Axis::kZ, z_travel, "RISE",
     fmt::format("rise to {} in: above the highest thing in the world ({:.4g}) by {:.4g} with the "
                 "load's {:.4g} below the finger tips (IV.7.2's rise-above)",
                 Num(z_travel), top, clearance, below));
  // A load just grasped from the table still rests on it as the rise begins (docs/predictions.md,
  // "standing").
  if (!out.empty() && out.back().label == label + "/RISE") {
    const std::vector<int> on_table = PartsOnTable(*state, true);
    for (const int q : on_table) {
      const bool in_load = q == state->held.part ||
                           std::any_of(state->held.carried.begin(), state->held.carried.end(),
                                       [q](const auto& c) { return c.first == q; });
      if (in_load)
        out.back().standing_also.push_back(StandingPair("TABLE", state->scene.part(q).name));
    }
  }
  go(Axis::kRZ, a1, "TURN",
     fmt::format("turn to {:.4g} deg, the goal's orientation, above everything",
                 ToDegrees(a1) + 0.0));
  go(Axis::kX, p1.x(), "TRAVEL-X", fmt::format("travel to x = {} above everything", Num(p1.x())));
  go(Axis::kY, p1.y(), "TRAVEL-Y", fmt::format("travel to y = {} above everything", Num(p1.y())));
  go(Axis::kZ, p1.z(), "DESCEND",
     fmt::format("descend to z = {}: the swept volume of the hand and its load meets nothing",
                 Num(p1.z())));
  state->SetHand(X_WH_goal, state->scene.hand.opening);
  return out;
}

namespace {

// The next INSERT's path through a part grasped for the hole it carries (IV.1.3: the grasp must
// hold through the operation that follows): the peg's cylinder along the hole's axis, out of
// each of its mouths by the peg's length (which mouth the peg comes in by is chosen at the
// approach, and a long peg may come out of the other). A finger over a mouth would be in the
// peg's way. Nothing when the part is not the hole's, or holds the peg too.
std::optional<spatial::SpatialObject> InsertPath(const SceneModel& scene,
                                                 const spatial::ScenePoses& poses,
                                                 const AssemblyStep& insert, int part) {
  const sexpr::Node* a = insert.Arg("OBJ1");
  const sexpr::Node* b = insert.Arg("OBJ2");
  if (a == nullptr || b == nullptr) return std::nullopt;
  const CylinderFeature hole = ResolveCylinder(scene, poses, *b, true);
  if (hole.part != part) return std::nullopt;
  const CylinderFeature peg = ResolveCylinder(scene, poses, *a, false);
  if (peg.part == part) return std::nullopt;
  // One solid beyond each mouth, none inside the part (no finger can be there): a solid across
  // it would cover every angle about an axis through it (a PGSET's polar ranges).
  spatial::SpatialObject path;
  path.name = "INSERT-PATH";
  path.kind = spatial::ObjectKind::kVolume;
  for (const double end : {-1.0, 1.0}) {
    const RigidTransform X_WS =
        hole.X_WC * RigidTransform(Eigen::Vector3d(0, 0, end * (hole.length + peg.length) / 2));
    path.solids.push_back(spatial::MakeSolid(
        fmt::format("of [{}] out of [{} {}]'s {} mouth", peg.part_name, hole.part_name,
                    hole.component_name, end > 0 ? "+z" : "-z"),
        0, Primitive::Cylinder(std::min(peg.radius, hole.radius), peg.length), X_WS));
  }
  return path;
}

}  // namespace

StepPlan PlanGraspStep(PlanState* state, const Scenario& scenario, const AssemblyStep& step,
                       const AssemblyStep* next, const ErrorPolicy& policy) {
  const RobotModel& robot = scenario.robot;
  const int part = StepPart(state->scene, step);
  const Part& p = state->scene.part(part);
  if (state->held.part >= 0)
    throw InfeasibleError(fmt::format("{}: GRASP of [{}]: the hand already holds [{}]",
                                      step.loc.ToString(), p.name,
                                      state->scene.part(state->held.part).name));
  const std::string label = "GRASP/" + p.name;
  spatial::ScenePoses poses = spatial::NominalScenePoses(state->scene);
  poses.X_WH = state->X_WH();
  const RigidTransform X_WP = poses.X_WP[static_cast<std::size_t>(part)];
  pickplace::GraspWorld w = pickplace::MakeGraspWorld(state->scene, robot, poses, part);
  const std::optional<spatial::SpatialObject> path =
      next != nullptr && next->op == "INSERT" ? InsertPath(state->scene, poses, *next, part)
                                              : std::nullopt;
  if (path) w.world = w.world.With(*path);

  // The grasp must also hold where the part goes next (IV.1.3): at the vise for PLACE-IN-VISE.
  std::vector<pickplace::PrunedGset> gsets;
  std::optional<RigidTransform> dest;
  std::string dest_why;
  StepPlan out;
  if (next != nullptr && next->op == "PLACE-IN-VISE" && state->scene.vise) {
    // The destination world: the vise as it will be (open), the part moved there.
    for (bool flip : {false, true}) {
      std::string why;
      const std::optional<RigidTransform> X_WP_dest = VisePose(*state, part, flip, &why);
      if (!X_WP_dest) break;
      const std::vector<pickplace::PrunedGset> at_start = pickplace::GraspSets(w, X_WP);
      const std::vector<pickplace::PrunedGset> at_dest = pickplace::GraspSets(w, *X_WP_dest);
      std::vector<pickplace::PrunedGset> both =
          pickplace::IntersectGraspRanges({at_start, at_dest});
      if (pickplace::ChooseGrasp(both, w, X_WP)) {
        gsets = std::move(both);
        dest = X_WP_dest;
        dest_why = why;
        break;
      }
    }
  }
  if (!dest) gsets = pickplace::GraspSets(w, X_WP);
  const std::optional<pickplace::GraspChoice> c = pickplace::ChooseGrasp(gsets, w, X_WP);
  if (!c) {
    std::string blocked;
    for (const pickplace::PrunedGset& g : gsets) {
      blocked += fmt::format("; {} of {}: {}", ToString(g.gset.kind), g.gset.component_name,
                             g.accessible ? std::string(ToString(g.status())) : g.reason);
      for (const pickplace::Blocker& b : g.blocked_by)
        blocked += fmt::format(" (blocked by {} {} at the {})", b.object, b.solid, b.hand_piece);
    }
    throw InfeasibleError(fmt::format("{}: GRASP of [{}]: no legal grasp{}{}", step.loc.ToString(),
                                      p.name, dest ? " at both its place and the vise" : "",
                                      blocked));
  }
  const RigidTransform X_WH = c->X_WH;
  if (std::abs(X_WH.rotation()(2, 2) - 1.0) > 1e-6)
    throw InfeasibleError(fmt::format("{}: GRASP of [{}]: the chosen grasp tilts the hand",
                                      step.loc.ToString(), p.name));
  out.notes.push_back(fmt::format("Grasp (IV.6): {}.", Describe(*c, p)));
  if (dest) out.notes.push_back("Chosen to hold at the vise too: " + dest_why + ".");

  // Open wide enough for the fingers to pass either side with the uncertainty of where the part
  // is: its placement, x's accuracy, g's accuracy.
  const Placement* pl = state->scene.PlacementOf(part);
  const double clear = pl->uncertainty.position_radius + robot.axis(Axis::kX).accuracy +
                       robot.axis(Axis::kG).accuracy + 0.02;
  const double g_open = std::min(c->opening + 2 * clear, robot.hand.max_opening);
  if (g_open < c->opening + 2 * (clear - 0.02))
    throw InfeasibleError(fmt::format(
        "{}: GRASP of [{}]: the fingers cannot open {:.4g} in (the part {:.4g} wide + 2 x {:.4g})",
        step.loc.ToString(), p.name, c->opening + 2 * clear, c->opening, clear));
  if (state->scene.hand.opening < g_open - 1e-9) {
    out.motions.push_back(
        Move(step, label + "/OPEN", Axis::kG, state->scene.hand.opening, g_open, policy,
             fmt::format("open to {} in: the part's {:.4g} + 2 x {:.4g} (its "
                         "placement {:.4g} + x and g accuracy + 0.02)",
                         Num(g_open), c->opening, clear, pl->uncertainty.position_radius)));
    state->scene.hand.opening = g_open;
  }
  // Above the grasp, then straight down with the part left out of the world (the fingers pass
  // beside it).
  const double above = pl->uncertainty.z + robot.axis(Axis::kZ).accuracy + 0.1;
  const RigidTransform X_above(X_WH.rotation(), X_WH.translation() + Eigen::Vector3d(0, 0, above));
  for (PlannedMotion& m : Transfer(state, scenario, step, X_above, label, policy, -1))
    out.motions.push_back(std::move(m));
  {
    const spatial::SpatialWorld world = StateWorld(*state, {part});
    CheckSegment(world, CarriedObject(*state, robot, X_above),
                 X_WH.translation() - X_above.translation(),
                 step.loc.ToString() + ": " + label + "/DOWN");
  }
  out.motions.push_back(Move(
      step, label + "/DOWN", Axis::kZ, X_above.translation().z(), X_WH.translation().z(), policy,
      fmt::format("down to the grasp, finger tips at z = {}", Num(X_WH.translation().z()))));
  // Close: past the part's width so that the fingers stop on it (they stop when both touch it);
  // then the reading says whether they closed on the part.
  const double g_acc = robot.axis(Axis::kG).accuracy;
  const double g_res = robot.axis(Axis::kG).resolution;
  const double squeeze = 2 * g_acc + 0.02;
  PlannedMotion close =
      Move(step, label + "/CLOSE", Axis::kG, g_open, std::max(0.0, c->opening - squeeze), policy,
           fmt::format("close to {:.4g} - {:.4g}: past the part so that the "
                       "fingers stop on it with the grip force",
                       c->opening, squeeze));
  close.expected_termination = "FORCE";  // the sim ends a close when both sides touch
  close.questions.clear();
  const double tol = 2 * g_acc + 2 * g_res + 0.005;
  close.after.push_back(WidthCheck("GPOS", c->opening, tol, label, "the fingers"));
  close.explain.push_back(fmt::format(
      "the part is {:.4g} wide between the pads: the reading must be within {:.4g} of it (2 x g "
      "accuracy + 2 x resolution + 0.005)",
      c->opening, tol));
  out.motions.push_back(std::move(close));

  // A part grasped as it hangs on a pin clamped in the vise is held turned by its tilt there.
  const std::optional<HangingTilt> tilt = TiltOnClampedPin(state->scene, part);
  // The part is in the hand.
  state->SetHand(X_WH, c->opening);
  state->held.part = part;
  state->held.X_HP = c->X_PH.inverse();
  state->held.uncertainty = GraspUncertainty(*pl, robot, c->gset.gset.kind);
  state->held.gset =
      fmt::format("{} of {}", ToString(c->gset.gset.kind), c->gset.gset.component_name);
  state->held.hang_tilt = tilt ? tilt->angle : 0.0;
  state->held.hang_why = tilt ? tilt->explanation : std::string();
  // Rounded as the motions' numbers are (1e-5 in; the angle to 1e-6 deg), so that the last bits of
  // the grasp's arithmetic do not show.
  const auto round = [](double v, double per) { return std::round(v * per) / per + 0.0; };
  const Eigen::Vector3d& p_hand = X_WH.translation();
  out.info = {{"grasp", state->held.gset},
              {"opening", c->opening},
              {"hand", {round(p_hand.x(), 1e5), round(p_hand.y(), 1e5), round(p_hand.z(), 1e5)}},
              {"hand_angle_deg", round(ToDegrees(Yaw(X_WH.rotation())), 1e6)}};
  return out;
}

StepPlan PlanPlaceInViseStep(PlanState* state, const Scenario& scenario, const AssemblyStep& step,
                             const ErrorPolicy& policy) {
  const RobotModel& robot = scenario.robot;
  const int part = StepPart(state->scene, step);
  const Part& p = state->scene.part(part);
  const std::string label = "PLACE-IN-VISE/" + p.name;
  if (!state->scene.vise)
    throw InfeasibleError(
        fmt::format("{}: {}: the workcell has no vise", step.loc.ToString(), label));
  if (state->held.part != part)
    throw InfeasibleError(fmt::format("{}: PLACE-IN-VISE of [{}]: the hand does not hold it",
                                      step.loc.ToString(), p.name));
  if (state->clamped >= 0)
    throw InfeasibleError(fmt::format("{}: PLACE-IN-VISE of [{}]: the vise holds [{}]",
                                      step.loc.ToString(), p.name,
                                      state->scene.part(state->clamped).name));
  Vise& v = *state->scene.vise;
  StepPlan out;
  // The destination: the one that keeps the grasp's fingers clear of the jaws, closed on the part.
  const spatial::SpatialWorld world = StateWorld(*state, {part});
  const double diameter = [&] {
    double d = 0;
    for (const Component& c : p.components)
      if (c.primitive.type == PrimitiveType::kCylinder) d = std::max(d, 2 * c.primitive.radius);
    return d;
  }();
  PlanState closed = *state;
  closed.scene.vise->opening = diameter;
  const spatial::SpatialWorld world_closed = StateWorld(closed, {part});
  std::optional<RigidTransform> X_WP_dest;
  std::string why;
  for (bool flip : {false, true}) {
    std::string w;
    const std::optional<RigidTransform> d = VisePose(*state, part, flip, &w);
    if (!d) break;
    const RigidTransform X_WH_d = *d * state->held.X_HP.inverse();
    spatial::IntersectOptions io;
    spatial::IntersectionStats stats;
    const spatial::SpatialObject hand =
        spatial::HandObject(robot.hand, X_WH_d, state->scene.hand.opening);
    if (std::abs(X_WH_d.rotation()(2, 2) - 1.0) > 1e-6) continue;
    io.inflate = 0.01;  // clear by more than touching
    if (pickplace::SweepCollides(world_closed, hand, Eigen::Vector3d(0, 0, 1e-6), io, &stats))
      continue;
    X_WP_dest = d;
    why = w;
    break;
  }
  if (!X_WP_dest)
    throw InfeasibleError(fmt::format(
        "{}: PLACE-IN-VISE of [{}]: no clamping pose keeps the fingers ({}) clear of the jaws, or "
        "the part has no horizontal cylinder to clamp",
        step.loc.ToString(), p.name, state->held.gset));
  out.notes.push_back("Clamping pose: " + why + ".");
  const double clear = state->held.uncertainty.position_radius + robot.axis(Axis::kY).accuracy +
                       robot.axis(Axis::kVG).accuracy + 0.02;
  const double vg_open = diameter + 2 * clear;
  if (v.opening < vg_open) {
    out.motions.push_back(Move(step, label + "/OPEN-VISE", Axis::kVG, v.opening, vg_open, policy,
                               fmt::format("open the jaws to {} in: the part's {:.4g} + 2 x "
                                           "{:.4g}",
                                           Num(vg_open), diameter, clear)));
    v.opening = vg_open;
  }
  const RigidTransform X_WH_dest = *X_WP_dest * state->held.X_HP.inverse();
  const double above = state->held.uncertainty.z + robot.axis(Axis::kZ).accuracy + 0.1;
  const RigidTransform X_above(X_WH_dest.rotation(),
                               X_WH_dest.translation() + Eigen::Vector3d(0, 0, above));
  for (PlannedMotion& m : Transfer(state, scenario, step, X_above, label, policy))
    out.motions.push_back(std::move(m));
  CheckSegment(world, CarriedObject(*state, robot, X_above),
               X_WH_dest.translation() - X_above.translation(),
               step.loc.ToString() + ": " + label + "/DOWN");
  out.motions.push_back(Move(step, label + "/DOWN", Axis::kZ, X_above.translation().z(),
                             X_WH_dest.translation().z(), policy,
                             "down between the open jaws: the part's axis at the jaws' "
                             "mid-height"));
  state->SetHand(X_WH_dest, state->scene.hand.opening);
  const double vg_acc = robot.axis(Axis::kVG).accuracy;
  const double squeeze = 2 * vg_acc + 0.02;
  PlannedMotion close =
      Move(step, label + "/CLAMP", Axis::kVG, v.opening, std::max(0.0, diameter - squeeze), policy,
           fmt::format("close the jaws to {:.4g} - {:.4g}: past the part, so "
                       "that they stop on it with the vise's grip",
                       diameter, squeeze));
  close.expected_termination = "FORCE";  // the sim ends a close when both sides touch
  close.questions.clear();
  const double tol = 2 * vg_acc + 2 * robot.axis(Axis::kVG).resolution + 0.005;
  close.after.push_back(WidthCheck("VGPOS", diameter, tol, label, "the jaws"));
  out.motions.push_back(std::move(close));
  v.opening = diameter;
  // In the vise: its pose in V, its uncertainty along the jaws' axis what it was in the hand.
  Placement* pl = MutablePlacement(&state->scene, part);
  pl->frame = PlacementFrame::kVise;
  pl->X_FP = v.X_TV(v.angle).inverse() * *X_WP_dest;
  pl->uncertainty = state->held.uncertainty;
  pl->uncertainty.across = robot.axis(Axis::kVG).accuracy;  // the jaws center it between them
  // Along the jaws (V's x) it is where the hand put it: what the grasp knew in that direction and
  // the hand's accuracy when it put it there.
  {
    const Eigen::Matrix3d R_H = X_WH_dest.rotation();
    const Eigen::Vector3d x_V = v.X_TV(v.angle).rotation().col(0);
    pl->uncertainty.along = state->held.uncertainty.Toward(R_H.col(0), R_H.col(1), x_V) +
                            std::max(robot.axis(Axis::kX).accuracy, robot.axis(Axis::kY).accuracy);
  }
  state->clamped = part;
  out.info = {
      {"vise_pose",
       {pl->X_FP.translation().x(), pl->X_FP.translation().y(), pl->X_FP.translation().z()}}};
  return out;
}

StepPlan PlanUngraspStep(PlanState* state, const Scenario& scenario, const AssemblyStep& step,
                         const ErrorPolicy& policy) {
  const RobotModel& robot = scenario.robot;
  const int part = StepPart(state->scene, step);
  const Part& p = state->scene.part(part);
  if (state->held.part != part)
    throw InfeasibleError(fmt::format(
        "{}: UNGRASP of [{}]: the hand holds {}", step.loc.ToString(), p.name,
        state->held.part < 0 ? "nothing" : "[" + state->scene.part(state->held.part).name + "]"));
  const std::string label = "UNGRASP/" + p.name;
  StepPlan out;
  // Nothing but the hand holds it (out of the vise, the pin pushed home: the piston and all it
  // carries in the air): it is put down first, where it started on the table, turned as it is.
  const std::vector<int> joined = state->Joined(part);
  const bool in_vise = state->clamped == part ||
                       (state->clamped >= 0 &&
                        std::find(joined.begin(), joined.end(), state->clamped) != joined.end());
  const RigidTransform X_WP_now = state->X_WH() * state->held.X_HP;
  double bottom = ZExtent(p, X_WP_now).first;
  std::string lowest = p.name;
  for (const auto& [q, X_HQ] : state->held.carried) {
    const double b = ZExtent(state->scene.part(q), state->X_WH() * X_HQ).first;
    if (b < bottom) {
      bottom = b;
      lowest = state->scene.part(q).name;
    }
  }
  if (!in_vise && bottom > 0.02) {
    const spatial::ScenePoses start = spatial::NominalScenePoses(scenario.scene);
    const Placement* pl0 = scenario.scene.PlacementOf(part);
    if (pl0 == nullptr || pl0->frame != PlacementFrame::kTable ||
        !start.placed[static_cast<std::size_t>(part)])
      throw InfeasibleError(fmt::format(
          "{}: UNGRASP of [{}]: nothing holds it but the hand, and it has no place on the table "
          "to be put down on (the scene does not start it there)",
          step.loc.ToString(), p.name));
    const RigidTransform X_WP0 = start.X_WP[static_cast<std::size_t>(part)];
    if (std::abs((X_WP_now.rotation() * X_WP0.rotation().transpose())(2, 2) - 1) > 1e-6)
      throw InfeasibleError(fmt::format(
          "{}: UNGRASP of [{}]: nothing holds it but the hand, and it is not as it stood on the "
          "table, turned about z, to be put down",
          step.loc.ToString(), p.name));
    // On the table the held part's bottom was at its start's; what it carries may hang lower.
    const double lift = ZExtent(p, X_WP_now).first - bottom;
    const double u = state->held.uncertainty.z + robot.axis(Axis::kZ).accuracy;
    const double above = u + 0.05;
    const Eigen::Vector3d p_rest(X_WP0.translation().x(), X_WP0.translation().y(),
                                 X_WP0.translation().z() + lift);
    const RigidTransform X_WH_above =
        RigidTransform(X_WP_now.rotation(), p_rest + Eigen::Vector3d(0, 0, above)) *
        state->held.X_HP.inverse();
    out.notes.push_back(fmt::format(
        "Put down: nothing but the hand holds [{}]; it goes back to where it started on the table "
        "({}, {}), {} lowest, and is lowered onto it.",
        p.name, Num(p_rest.x()), Num(p_rest.y()), lowest));
    for (PlannedMotion& m :
         Transfer(state, scenario, step, X_WH_above, label + "/PUT-DOWN", policy))
      out.motions.push_back(std::move(m));
    const double z_above = X_WH_above.translation().z();
    const double z_rest = z_above - above;
    const double res = robot.axis(Axis::kZ).resolution;
    out.motions.push_back(GuardedMove(
        step, label + "/PUT-DOWN/LOWER", Axis::kZ, z_above, z_rest - u - 2 * res, "detect-contact",
        DesiredContact(FeatureName{lowest, "*", "*"}, FeatureName{"TABLE", "TOP", ""}, z_rest, u),
        policy,
        fmt::format("down until [{}] rests on the table: at {} within {:.4g} (the height's "
                    "uncertainty in the hand + z accuracy); the motion goes {:.4g} past it",
                    lowest, Num(z_rest), u, u + 2 * res)));
    state->SetHand(RigidTransform(X_WH_above.rotation(),
                                  X_WH_above.translation() - Eigen::Vector3d(0, 0, above)),
                   state->scene.hand.opening);
  }
  const double g0 = state->scene.hand.opening;
  const double clear = state->held.uncertainty.position_radius + robot.axis(Axis::kX).accuracy +
                       robot.axis(Axis::kG).accuracy;
  const double g1 = std::min(g0 + 2 * clear, robot.hand.max_opening);
  if (g1 <= g0)
    throw InfeasibleError(fmt::format("{}: UNGRASP of [{}]: the fingers cannot open beyond {:.4g}",
                                      step.loc.ToString(), p.name, g0));
  const auto [lo, top] = ZExtent(p, state->held.X_HP);
  (void)lo;
  const double rise = std::max(top, 0.0) + robot.axis(Axis::kZ).accuracy +
                      state->held.uncertainty.z + state->held.uncertainty.position_radius;
  PlannedMotion open = Move(
      step, label + "/OPEN", Axis::kG, g0, g1, policy,
      fmt::format("open the fingers from {} to {} in: each clears its face by {:.4g} = placement "
                  "in the hand {:.4g} + x accuracy {:.4g} + g accuracy {:.4g}",
                  Num(g0), Num(g1), clear, state->held.uncertainty.position_radius,
                  robot.axis(Axis::kX).accuracy, robot.axis(Axis::kG).accuracy));
  out.motions.push_back(std::move(open));
  const RigidTransform X0 = state->X_WH();
  const double z0 = X0.translation().z();
  PlannedMotion up =
      Move(step, label + "/RISE", Axis::kZ, z0, z0 + rise, policy,
           fmt::format("rise {} in: the part's top is {:.4g} above the finger tips; + z accuracy "
                       "{:.4g} + the placement's uncertainty {:.4g} (height) and {:.4g}",
                       Num(rise), std::max(top, 0.0), robot.axis(Axis::kZ).accuracy,
                       state->held.uncertainty.z, state->held.uncertainty.position_radius));
  // A part that swung onto the fingers still leans on them as they rise off it.
  for (const int q : PartsSwingingOntoHand(*state, robot.hand))
    up.standing_also.push_back(StandingPair("HAND", state->scene.part(q).name));
  out.motions.push_back(std::move(up));
  // Let go: the part stays where it is (in the vise, or where the operation left it).
  const RigidTransform X_WP = X0 * state->held.X_HP;
  if (state->clamped != part) {
    Placement* pl = MutablePlacement(&state->scene, part);
    pl->frame = PlacementFrame::kTable;
    pl->X_FP = X_WP;
    pl->uncertainty = state->held.uncertainty;
  }
  state->held = HeldGrasp{};
  state->SetHand(RigidTransform(X0.rotation(), X0.translation() + Eigen::Vector3d(0, 0, rise)), g1);
  return out;
}

StepPlan PlanRemoveFromViseStep(PlanState* state, const Scenario& scenario,
                                const AssemblyStep& step, const ErrorPolicy& policy) {
  const RobotModel& robot = scenario.robot;
  const int part = StepPart(state->scene, step);
  const Part& p = state->scene.part(part);
  const std::string label = "REMOVE-FROM-VISE/" + p.name;
  if (state->held.part != part)
    throw InfeasibleError(fmt::format("{}: REMOVE-FROM-VISE of [{}]: the hand does not hold it",
                                      step.loc.ToString(), p.name));
  if (state->clamped < 0 || !state->scene.vise)
    throw InfeasibleError(fmt::format("{}: REMOVE-FROM-VISE of [{}]: the vise holds nothing",
                                      step.loc.ToString(), p.name));
  Vise& v = *state->scene.vise;
  const int in_vise = state->clamped;
  const Part& q = state->scene.part(in_vise);
  StepPlan out;
  const double clear = state->held.uncertainty.position_radius + robot.axis(Axis::kVG).accuracy;
  const double vg1 = v.opening + 2 * clear + 0.02;
  out.motions.push_back(Move(step, label + "/OPEN-VISE", Axis::kVG, v.opening, vg1, policy,
                             fmt::format("open the jaws from {} to {}: each clears [{}] by "
                                         "{:.4g} + 0.01",
                                         Num(v.opening), Num(vg1), q.name, clear)));
  v.opening = vg1;
  // What the jaws held now goes with the held part (it is on it, or it is it), and so does
  // everything fitted to either (the rod on the pin in the piston).
  const RigidTransform X_WH = state->X_WH();
  const RigidTransform X_WQ = state->PartPose(in_vise);
  Placement* pl = MutablePlacement(&state->scene, in_vise);
  pl->frame = PlacementFrame::kTable;
  pl->X_FP = X_WQ;
  state->clamped = -1;
  for (const int j : state->Joined(part))
    state->held.carried.emplace_back(j, X_WH.inverse() * state->PartPose(j));
  if (in_vise != part && std::none_of(state->held.carried.begin(), state->held.carried.end(),
                                      [&](const auto& c) { return c.first == in_vise; }))
    throw InfeasibleError(
        fmt::format("{}: REMOVE-FROM-VISE of [{}]: the vise holds [{}], which is not fitted to it",
                    step.loc.ToString(), p.name, q.name));
  // Rise clear of the jaws: the lowest point of what comes out above their top.
  const double jaw_top = (v.X_TV(v.angle) * Eigen::Vector3d(0, 0, v.jaw_size.z() / 2)).z();
  const auto [lo_q, hi_q] = ZExtent(q, X_WQ);
  (void)hi_q;
  const double rise = std::max(0.0, jaw_top - lo_q) + robot.axis(Axis::kZ).accuracy + 0.05;
  out.motions.push_back(Move(step, label + "/RISE", Axis::kZ, X_WH.translation().z(),
                             X_WH.translation().z() + rise, policy,
                             fmt::format("rise {} in: [{}]'s bottom clears the jaws' top by "
                                         "z accuracy + 0.05",
                                         Num(rise), q.name)));
  state->SetHand(RigidTransform(X_WH.rotation(), X_WH.translation() + Eigen::Vector3d(0, 0, rise)),
                 state->scene.hand.opening);
  return out;
}

StepPlan PlanInsertApproach(PlanState* state, const Scenario& scenario, const AssemblyStep& step,
                            const ErrorPolicy& policy) {
  StepPlan out;
  const sexpr::Node* a = step.Arg("OBJ1");
  const sexpr::Node* b = step.Arg("OBJ2");
  if (a == nullptr || b == nullptr || state->held.part < 0) return out;
  // Resolve in the state's scene with the hand where it is.
  const Scenario here = ScenarioAt(scenario, *state);
  const InsertSetup s0 = ResolveInsert(here, *a, *b);
  const CylinderFeature& fixed = s0.fixed();
  const CylinderFeature& moving = s0.moving();
  const Eigen::Vector3d axis_f = fixed.X_WC.rotation().col(2);
  // Already lined up (a scene that starts at the insertion): nothing to do.
  const Eigen::Vector3d axis_m = moving.X_WC.rotation().col(2);
  const Eigen::Vector3d off = moving.X_WC.translation() - fixed.X_WC.translation();
  const Eigen::Vector3d radial = off - off.dot(axis_f) * axis_f;
  if (std::abs(std::abs(axis_m.dot(axis_f)) - 1) < 1e-6 && radial.norm() < 1e-6) return out;
  // The fixed cylinder's free end: away from the vise's jaws when it is clamped, else the end
  // nearer the moving part.
  double side = axis_f.dot(off) >= 0 ? 1.0 : -1.0;
  if (state->clamped == fixed.part && state->scene.vise) {
    const Vise& v = *state->scene.vise;
    const Eigen::Vector3d jaw_center = v.X_TV(v.angle) * Eigen::Vector3d(-v.jaw_size.x() / 2, 0, 0);
    side = axis_f.dot(fixed.X_WC.translation() - jaw_center) >= 0 ? 1.0 : -1.0;
  }
  const Eigen::Vector3d face = fixed.X_WC.translation() + side * 0.5 * fixed.length * axis_f;
  // Turn the hand about z so that the moving cylinder's axis is along the fixed one's (the
  // smaller of the two turns that do).
  const RigidTransform X_WH = state->X_WH();
  const double ang_m = std::atan2(axis_m.y(), axis_m.x());
  const double ang_f = std::atan2(axis_f.y(), axis_f.x());
  if (std::abs(axis_m.z()) > 1e-6)
    throw InfeasibleError(fmt::format("{}: the held [{} {}]'s axis is not horizontal in the hand",
                                      step.loc.ToString(), moving.part_name,
                                      moving.component_name));
  double turn = Wrap(ang_f - ang_m);
  if (std::abs(Wrap(turn + kPi)) < std::abs(turn)) turn = Wrap(turn + kPi);
  const Eigen::Matrix3d R = RotationZ(turn) * X_WH.rotation();
  // The moving center on the axis, its mouth `standoff` out from the face.
  const double u = s0.uncertainty.along_x();
  const double standoff = 2 * u + 0.01;
  const Eigen::Vector3d c_new = face + side * axis_f * (standoff + 0.5 * moving.length);
  // The hand: the moving center's offset from the hand, turned.
  const Eigen::Vector3d p_H_center = X_WH.inverse() * moving.X_WC.translation();
  const RigidTransform X_goal(R, c_new - R * p_H_center);
  out.notes.push_back(fmt::format(
      "Approach: [{} {}] on [{} {}]'s axis, its mouth {:.4g} in out from the free end (2 x the "
      "uncertainty along the fit {:.4g} + 0.01).",
      moving.part_name, moving.component_name, fixed.part_name, fixed.component_name, standoff, u));
  try {
    for (PlannedMotion& m : Transfer(state, scenario, step, X_goal, step.op + "/APPROACH", policy))
      out.motions.push_back(std::move(m));
  } catch (const InfeasibleError& e) {
    throw InfeasibleError(fmt::format(
        "{}; the start of the insertion puts [{} {}] on [{} {}]'s axis with its mouth {:.4g} in "
        "out from the free end, 2 x the uncertainty along the fit ({}) + 0.01, and there the held "
        "part "
        "does not fit",
        e.what(), moving.part_name, moving.component_name, fixed.part_name, fixed.component_name,
        standoff, s0.uncertainty.explanation));
  }
  return out;
}

void AfterInsert(PlanState* state, const OperationPlan& op) {
  const InsertSetup& s = op.setup;
  double x_end = 0;
  for (const PlannedMotion& m : op.motions) {
    if (m.axis == Axis::kX && m.absolute && m.amount_expr.empty()) x_end = m.end;
  }
  // Readings in LOCAL-REF are the moving center minus the face (insert_setup.h): mated, y = z =
  // 0; the hand turned back to its starting angle.
  const RigidTransform X_WH(s.X_WH.rotation(), s.X_WLocal * Eigen::Vector3d(x_end, 0, 0));
  // The fit's axis is the fixed feature's: R's x through its face's center.
  const RigidTransform X_FW = state->PartPose(s.fixed().part).inverse();
  state->fits.push_back(Fit{s.moving().part, s.fixed().part, X_FW * s.X_WR.translation(),
                            X_FW.rotation() * s.X_WR.rotation().col(0)});
  state->SetHand(X_WH, state->scene.hand.opening);
}

StepPlan PlanPushIntoStep(PlanState* state, const Scenario& scenario, const AssemblyStep& step,
                          const ErrorPolicy& policy) {
  const RobotModel& robot = scenario.robot;
  const int peg = StepPart(state->scene, step);
  const Part& pp = state->scene.part(peg);
  const std::string label = "PUSH-INTO/" + pp.name;
  auto fail = [&](const std::string& why) {
    return InfeasibleError(
        fmt::format("{}: PUSH-INTO of [{}]: {}", step.loc.ToString(), pp.name, why));
  };
  if (state->held.part < 0) throw fail("the hand holds nothing");
  auto carried = std::find_if(state->held.carried.begin(), state->held.carried.end(),
                              [&](const auto& c) { return c.first == peg; });
  if (carried == state->held.carried.end())
    throw fail(fmt::format("it is not in [{}], which the hand holds",
                           state->scene.part(state->held.part).name));
  if (!state->scene.vise) throw fail("the workcell has no vise to push it against");
  if (state->clamped >= 0) throw fail("the vise holds a part: its jaws cannot close");
  // The FITS-IN constraints: the one with a hole of the held part is the push's goal.
  const sexpr::Node* st = step.Arg("SUCH-THAT");
  std::vector<const sexpr::Node*> fits;
  if (st != nullptr) {
    if (st->Head() == "FITS-IN") fits.push_back(st);
    if (st->Head() == "AND")
      for (std::size_t i = 1; i < st->size(); ++i)
        if ((*st)[i].Head() == "FITS-IN") fits.push_back(&(*st)[i]);
  }
  const Scenario here = ScenarioAt(scenario, *state);
  std::optional<InsertSetup> goal;
  for (const sexpr::Node* f : fits) {
    if (f->size() != 3 || !(*f)[2].IsList() || (*f)[2].size() < 1 || !(*f)[2][0].IsSymbol() ||
        state->scene.FindPart((*f)[2][0].text) != state->held.part)
      continue;
    const InsertSetup s = ResolveInsert(here, (*f)[1], (*f)[2]);
    if (s.fixed().part == peg && s.moving().part == state->held.part) goal = s;
  }
  if (!goal)
    throw fail(
        fmt::format("its SUCH-THAT names no (FITS-IN [{}] [{} HOLE]) with a hole of the "
                    "part in the hand",
                    pp.name, state->scene.part(state->held.part).name));
  const CylinderFeature& pin = goal->fixed();
  const CylinderFeature& hole = goal->moving();
  const Eigen::Vector3d a = pin.X_WC.rotation().col(2);
  if (std::abs(a.z()) > 1e-6) throw fail("its axis is not horizontal");
  const double o = (pin.X_WC.translation() - hole.X_WC.translation()).dot(a);
  const double s = o >= 0 ? 1.0 : -1.0;  // the side the peg sticks out of the hole on
  const double free_play = 0.5 * (hole.length - pin.length);
  if (free_play < 0)
    throw fail(fmt::format("it is longer ({:.4g} in) than [{} {}] ({:.4g} in)", pin.length,
                           hole.part_name, hole.component_name, hole.length));
  const double d = std::abs(o) - free_play;  // how far it must go in
  if (d <= robot.axis(Axis::kX).resolution) throw fail("it is in already");
  // The jaws' front face (V's x = 0, facing +x), closed: the peg's protruding end comes to it
  // pointing along -x_V, at the jaws' mid-height, on their middle.
  Vise& v = *state->scene.vise;
  const RigidTransform X_TV = v.X_TV(v.angle);
  const Eigen::Vector3d x_V = X_TV.rotation().col(0);
  if (std::abs(x_V.z()) > 1e-6) throw fail("the vise is turned: its jaws' face is not upright");
  const bool along_x = std::abs(x_V.x()) > 0.5;
  const Axis axis = along_x ? Axis::kX : Axis::kY;
  const int k = along_x ? 0 : 1;
  const double toward = -x_V[k] > 0 ? 1.0 : -1.0;  // the push's direction along the axis
  StepPlan out;
  out.motions.push_back(Move(step, label + "/CLOSE-VISE", Axis::kVG, v.opening, 0.0, policy,
                             "close the jaws: the peg is pushed against their front face "
                             "(Fig 1.3 (d): \"pushing it against the closed vise\")"));
  v.opening = 0.0;
  // Along the push, the peg's end is known to the held part's placement in the hand, the
  // axis's accuracy, and the depth the first push left (its reading's tolerance).
  const double acc = robot.axis(axis).accuracy, res = robot.axis(axis).resolution;
  const double u_end = state->held.uncertainty.position_radius + 2 * acc + 2 * res;
  const double u_depth = acc + 2 * res;
  const double standoff = u_end + 0.02;
  const RigidTransform X_WH = state->X_WH();
  const Eigen::Vector3d end_W = pin.X_WC.translation() + s * 0.5 * pin.length * a;
  const Eigen::Vector3d end_H = X_WH.inverse() * end_W;
  // Turn so that the protruding end points at the jaws (the smaller of the turns).
  const Eigen::Vector3d out_dir = s * a;
  double turn = Wrap(std::atan2(-x_V.y(), -x_V.x()) - std::atan2(out_dir.y(), out_dir.x()));
  const Eigen::Matrix3d R = RotationZ(turn) * X_WH.rotation();
  const double face_z = v.X_V_jaw(1, 0.0).translation().z();  // the jaws' mid-height in V
  const Eigen::Vector3d end_goal = X_TV * Eigen::Vector3d(standoff, 0, face_z);
  const RigidTransform X_goal(R, end_goal - R * end_H);
  out.notes.push_back(fmt::format(
      "Push: [{}]'s end that sticks out of [{} {}] ({:.4g} in beyond the {:.4g} in the hole "
      "leaves free) goes {:.4g} in before the closed jaws' face (its uncertainty along the push "
      "{:.4g} + 0.02), and the hand pushes it in.",
      pp.name, hole.part_name, hole.component_name, d, 2 * free_play, standoff, u_end));
  for (PlannedMotion& m : Transfer(state, scenario, step, X_goal, label + "/APPROACH", policy))
    out.motions.push_back(std::move(m));
  const double h0 = X_goal.translation()[k];
  const double touch = h0 + toward * standoff;  // the hand where the end meets the face
  const std::string end_feature = s * pin.X_WC.rotation().col(2).dot(a) > 0 ? "TOP" : "BOTTOM";
  const FeatureName face{"VISE", "*", "FRONT"};
  const double touch_end = touch + toward * (u_end + 2 * res);
  // The peg lies free in the clearance of the hole, pressed on it by its weight alone: when that
  // friction is below the contact threshold the hand cannot feel its end meet the face (it just
  // slides in), and the push starts from the standoff.
  const Part& hp = state->scene.part(hole.part);
  const double mu = state->scene.Friction(hp.MaterialOf(hp.component(hole.component)),
                                          pp.MaterialOf(pp.component(pin.component)));
  const double peg_weight_n = state->scene.PartMass(peg).mass_kg * kStandardGravity;
  const double peg_slides_n = mu * peg_weight_n;
  const double felt_n = robot.Parameter("detect-contact").value_or(0.0);
  const bool felt = peg_slides_n >= felt_n;
  double push_from = h0;
  if (felt) {
    out.motions.push_back(GuardedMove(
        step, label + "/TOUCH", axis, h0, touch_end, "detect-contact",
        DesiredContact(FeatureName{pin.part_name, pin.component_name, end_feature}, face, touch,
                       u_end),
        policy,
        fmt::format("towards the jaws until [{}]'s end meets their face, at {} within {:.4g} (its "
                    "uncertainty along the push); the motion goes {:.4g} past it",
                    pp.name, Num(touch), u_end, u_end + 2 * res)));
    push_from = touch;
  } else {
    out.notes.push_back(fmt::format(
        "No touch first: [{}] slides in [{} {}] under mu W = {:.3g} x {:.3g} N = {:.3g} N, less "
        "than the contact threshold {:.3g} N, so its end meeting the face cannot be felt.",
        pp.name, hole.part_name, hole.component_name, mu, peg_weight_n, peg_slides_n, felt_n));
  }
  // Pushed on, the peg slides into the hole until the held part's side meets the face as well:
  // the peg's end is then flush with the hole's mouth.
  const double seated = touch + toward * d;
  const double push_end = seated + toward * (u_end + u_depth + 2 * res);
  // The peg's end is pressed on the face from the touch on (docs/predictions.md, "standing").
  const std::pair<std::string, std::string> end_on_face = StandingPair(pp.name, "VISE");
  out.motions.push_back(GuardedMove(
      step, label + "/PUSH", axis, push_from, push_end, "inserting-force",
      DesiredContact(FeatureName{hole.part_name, "*", "*"}, face, seated, u_end + u_depth), policy,
      fmt::format("push on with up to the inserting force: [{}] slides {:.4g} in into [{} {}] "
                  "(its offset {:.4g} less the {:.4g} the hole leaves free on each side) until "
                  "[{}] meets the face too, at {} within {:.4g} (the end's {:.4g} + the first "
                  "push's depth {:.4g}); a stop before means it jammed",
                  pp.name, d, hole.part_name, hole.component_name, std::abs(o), free_play,
                  hole.part_name, Num(seated), u_end + u_depth, u_end, u_depth)));
  out.motions.back().standing_also.push_back(end_on_face);
  // Grasped as it hung tilted on the clamped pin, the held part is turned in the fingers about
  // their closing direction: its rim meets the face before its side, and the peg stands out by
  // that. Pressed on with the force that turns it in the fingers - their friction's torque about
  // the closing direction (FingerPatch, the simulator's grip model; physics.md, Grasping) over the
  // lever from the patch's middle down to where the face meets it (its lower rim, or the jaws'
  // bottom edge) - it squares against the face.
  double pressed = seated;
  if (state->held.hang_tilt > 0) {
    const HandModel& hm = robot.hand;
    const Part& held_part = state->scene.part(state->held.part);
    const FingerPatch patch = FingerPatchOf(hm, held_part, state->held.X_HP);
    const double w = patch.width();
    const double h = patch.height();
    const double mu_f = state->scene.Friction(hm.material, held_part.material);
    const double turn_nin = patch.TurningTorque(mu_f, hm.grip_force_n);  // N in
    const double lo_z = patch.lo_H.z();  // the part's lowest point in H
    // It hung low on the side away from the peg's protruding end (its weight is beyond the
    // bearing, the peg sticks out before it), so its bottom leans towards the face: the face
    // meets it as low as both reach - its lower rim, or the jaws' bottom edge, half their height
    // below the peg's end - below the patch's middle.
    const double lowest = std::max(lo_z, end_H.z() - 0.5 * v.jaw_size.z());
    const double lever = patch.center_H().z() - lowest;
    // Twice that: with 1.25 x it turned the piston 0.003 of its 0.016 rad before the force rose
    // past the guard (measured, without noise); the grip's patch and the face's friction are
    // only modelled.
    constexpr double kMargin = 2.0;
    const double force = kMargin * turn_nin / std::max(lever, 1e-3);
    const double stop = robot.Parameter("emergency-stop").value_or(0.0);
    if (force < stop) {
      const double squared = seated + toward * state->held.hang_tilt * lever;
      const double press_end = squared + toward * (u_end + u_depth + 2 * res);
      PlannedMotion sq = GuardedMove(
          step, label + "/SQUARE", axis, seated, press_end, "",
          DesiredContact(FeatureName{hole.part_name, "*", "*"}, face, 0.5 * (seated + squared),
                         0.5 * std::abs(squared - seated) + u_end + u_depth),
          policy,
          fmt::format(
              "press on to {:.3g} N, {:.3g} x what turns [{}] in the fingers: 2 mu F (w + h) "
              "/ 6 = 2 x {:.3g} x {:.3g} N x ({:.3g} + {:.3g}) / 6 = {:.3g} N in over the "
              "lever {:.3g} in down to where the face meets it: {}; it squares against the face, "
              "the hand "
              "going on up to the tilt times that lever, {:.4g} in",
              force, kMargin, held_part.name, mu_f, hm.grip_force_n, w, h, turn_nin, lever,
              state->held.hang_why, state->held.hang_tilt * lever));
      sq.guard_force_n = force;
      sq.standing_also.push_back(end_on_face);
      // ... and so is the held part's side, met at the push's end, where the face meets it (the
      // jaws' bottom edge on the piston, named by the jaw's BOTTOM: seen on 2 of 200 trials).
      sq.standing_also.push_back(StandingPair(hole.part_name, "VISE"));
      out.motions.push_back(std::move(sq));
      pressed = squared;
    } else {
      out.notes.push_back(fmt::format(
          "Not squared against the jaws: turning [{}] in the fingers needs {:.3g} N, not below "
          "the emergency stop {:.3g} N ({}).",
          held_part.name, force, stop, state->held.hang_why));
    }
  }
  const double back = seated - toward * (0.05 + u_end + u_depth);
  out.motions.push_back(Move(step, label + "/BACK-OFF", axis, pressed, back, policy,
                             fmt::format("back off to {}: clear of the face", Num(back))));
  // It starts where the push left the peg's end and the held part's side on the face.
  out.motions.back().standing_also.push_back(end_on_face);
  out.motions.back().standing_also.push_back(StandingPair(hole.part_name, "VISE"));
  // The state: the peg in the hole, flush with its mouth; the hand backed off.
  const Eigen::Vector3d a_H = X_WH.rotation().transpose() * a;
  carried->second = RigidTransform(Eigen::Vector3d(-s * d * a_H)) * carried->second;
  Eigen::Vector3d p_end = X_goal.translation();
  p_end[k] = back;
  state->SetHand(RigidTransform(X_goal.rotation(), p_end), state->scene.hand.opening);
  // Every FITS-IN asked for holds now, nominally.
  std::vector<RigidTransform> X_TP;
  for (std::size_t i = 0; i < state->scene.parts.size(); ++i) {
    X_TP.push_back(static_cast<int>(i) == state->held.part ? state->X_WH() * state->held.X_HP
                                                           : state->PartPose(static_cast<int>(i)));
  }
  for (const sexpr::Node* f : fits) {
    const GoalResult r = EvaluateGoal(*f, state->scene, X_TP);
    if (!r.met)
      throw fail(fmt::format("after the push {} does not hold: {}", f->ToString(), r.explanation));
  }
  return out;
}

}  // namespace lama::feedback
