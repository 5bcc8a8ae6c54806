#include "engine/constraints/goal.h"

#include <fmt/format.h>
#include <cmath>
#include <limits>

#include "engine/common/error.h"

namespace lama {
namespace {

struct ObjectRef {
  int part = -1;
  int component = -1;
};

ObjectRef Resolve(const sexpr::Node& ref, const SceneModel& scene) {
  if (!ref.IsList() || !ref.bracket || ref.size() == 0 || !ref[0].IsSymbol()) {
    throw InputError(ref.loc, "expected an object reference [PART] or [PART COMPONENT]");
  }
  ObjectRef out;
  out.part = scene.FindPart(ref[0].text);
  if (out.part < 0) {
    for (std::size_t p = 0; p < scene.parts.size() && ref.size() == 1; ++p) {
      const int c = scene.parts[p].FindComponent(ref[0].text);
      if (c >= 0) return {static_cast<int>(p), c};
    }
    throw InputError(ref[0].loc, "unknown part " + ref[0].text);
  }
  out.component = 0;
  if (ref.size() == 2) {
    out.component = scene.part(out.part).FindComponent(ref[1].text);
    if (out.component < 0) throw InputError(ref[1].loc, "unknown component " + ref[1].text);
  }
  return out;
}

// The first cylinder (or cylinder-hole) of the referenced object, as the peg or the hole of a fit.
const Component* FitComponent(const SceneModel& scene, const ObjectRef& ref, bool want_hole) {
  const Part& part = scene.part(ref.part);
  const Component& named = part.component(ref.component);
  auto matches = [&](const Component& c) {
    return c.primitive.is_cylindrical() && c.primitive.is_hole() == want_hole;
  };
  if (matches(named)) return &named;
  // [PIN] names the part; its cylinder is the peg. [ROD SMALL-END] names the solid around the
  // hole: take the hole linked to it.
  for (const Component& c : part.components) {
    if (matches(c) && (ref.component == 0 || c.parent == ref.component)) return &c;
  }
  return nullptr;
}

GoalResult FitsIn(const sexpr::Node& form, const sexpr::Node& peg_ref, const sexpr::Node& hole_ref,
                  const SceneModel& scene, const std::vector<RigidTransform>& X_TP,
                  const GoalTolerance& tol, bool partly, double depth, double max_depth) {
  const ObjectRef peg_obj = Resolve(peg_ref, scene);
  const ObjectRef hole_obj = Resolve(hole_ref, scene);
  const Component* peg = FitComponent(scene, peg_obj, false);
  const Component* hole = FitComponent(scene, hole_obj, true);
  if (peg == nullptr || hole == nullptr) {
    throw InputError(form.loc,
                     "FITS-IN needs a cylinder and a cylinder-hole; " +
                         std::string(peg == nullptr ? peg_ref.ToString() : hole_ref.ToString()) +
                         " has none");
  }
  const RigidTransform X_T_peg = X_TP.at(static_cast<std::size_t>(peg_obj.part)) * peg->X_PC;
  const RigidTransform X_T_hole = X_TP.at(static_cast<std::size_t>(hole_obj.part)) * hole->X_PC;
  const Eigen::Vector3d a_peg = X_T_peg.rotation().col(2);
  const Eigen::Vector3d a_hole = X_T_hole.rotation().col(2);
  const double angle = std::acos(std::min(1.0, std::abs(a_peg.dot(a_hole))));
  // Peg center in the hole's frame.
  const Eigen::Vector3d c = X_T_hole.inverse() * X_T_peg.translation();
  const double radial = std::hypot(c.x(), c.y());
  const double clearance = hole->primitive.radius - peg->primitive.radius;
  // Axial extents along the hole's axis.
  const double half_peg = peg->primitive.length / 2 * std::cos(angle);
  const double peg_lo = c.z() - half_peg, peg_hi = c.z() + half_peg;
  const double hole_lo = -hole->primitive.length / 2, hole_hi = hole->primitive.length / 2;
  const double overlap = std::min(peg_hi, hole_hi) - std::max(peg_lo, hole_lo);
  GoalResult r;
  const std::string what = peg_ref.ToString() + " in " + hole_ref.ToString();
  if (clearance <= 0) {
    r.explanation =
        what + fmt::format(": the peg (radius {:.5g}) is not smaller than the hole (radius {:.5g})",
                           peg->primitive.radius, hole->primitive.radius);
    return r;
  }
  if (angle > tol.angle) {
    r.explanation =
        what + fmt::format(": axes {:.4g} rad apart (tolerance {:.4g})", angle, tol.angle);
    return r;
  }
  if (radial > clearance + tol.position_tolerance) {
    r.explanation = what + fmt::format(": axes {:.5g} in apart (clearance {:.5g} + {:.4g})", radial,
                                       clearance, tol.position_tolerance);
    return r;
  }
  const double needed =
      partly ? (depth > 0 ? depth : 1e-9) : std::min(peg->primitive.length, hole->primitive.length);
  if (overlap < needed - tol.position_tolerance) {
    r.explanation =
        what + fmt::format(": {:.5g} in of axial overlap, {:.5g} needed", overlap, needed);
    return r;
  }
  if (partly && overlap > max_depth + tol.position_tolerance) {
    r.explanation = what + fmt::format(": {:.5g} in of axial overlap, at most {:.5g} wanted",
                                       overlap, max_depth);
    return r;
  }
  r.met = true;
  r.explanation = what + fmt::format(": coaxial ({:.3g} rad, {:.3g} in), {:.5g} in of overlap",
                                     angle, radial, overlap);
  return r;
}

void CollectFits(const sexpr::Node& form, const SceneModel& scene, std::vector<GoalFit>* out) {
  const std::string_view head = form.Head();
  if (head == "FITS-IN" && form.size() == 3) {
    const ObjectRef peg_obj = Resolve(form[1], scene);
    const ObjectRef hole_obj = Resolve(form[2], scene);
    const Component* peg = FitComponent(scene, peg_obj, false);
    const Component* hole = FitComponent(scene, hole_obj, true);
    if (peg == nullptr || hole == nullptr) return;
    const auto index = [&](const ObjectRef& o, const Component* c) {
      return static_cast<int>(c - scene.part(o.part).components.data());
    };
    out->push_back(
        GoalFit{peg_obj.part, index(peg_obj, peg), hole_obj.part, index(hole_obj, hole)});
    return;
  }
  if (head == "AND" || head == "OR" || head == "NOT" || head == "PARTLY") {
    for (std::size_t i = 1; i < form.size(); ++i) CollectFits(form[i], scene, out);
  }
}

}  // namespace

std::vector<GoalFit> GoalFits(const std::vector<sexpr::Node>& goals, const SceneModel& scene) {
  std::vector<GoalFit> out;
  for (const sexpr::Node& g : goals) CollectFits(g, scene, &out);
  return out;
}

GoalResult EvaluateGoal(const sexpr::Node& form, const SceneModel& scene,
                        const std::vector<RigidTransform>& X_TP, const GoalTolerance& tol) {
  const std::string_view head = form.Head();
  if (head == "AND" || head == "OR") {
    GoalResult out;
    out.met = head == "AND";
    for (std::size_t i = 1; i < form.size(); ++i) {
      GoalResult r = EvaluateGoal(form[i], scene, X_TP, tol);
      out.explanation += (out.explanation.empty() ? "" : "; ") + r.explanation;
      out.met = head == "AND" ? (out.met && r.met) : (out.met || r.met);
    }
    return out;
  }
  if (head == "NOT" && form.size() == 2) {
    GoalResult r = EvaluateGoal(form[1], scene, X_TP, tol);
    r.met = !r.met;
    r.explanation = "not: " + r.explanation;
    return r;
  }
  if (head == "FITS-IN" && form.size() == 3) {
    return FitsIn(form, form[1], form[2], scene, X_TP, tol, false, 0, 0);
  }
  if (head == "PARTLY" && form.size() >= 2 && form.size() <= 4 && form[1].Head() == "FITS-IN" &&
      form[1].size() == 3) {
    // (PARTLY (FITS-IN a b) [MIN-DEPTH [MAX-DEPTH]]), the depths in inches (III.5: "a range of
    // values of the distance of the constrained object inside the hole").
    double depth = 0;
    double max_depth = std::numeric_limits<double>::infinity();
    for (std::size_t i = 2; i < form.size(); ++i) {
      if (!form[i].IsNumber()) throw InputError(form[i].loc, "PARTLY: expected a depth in inches");
    }
    if (form.size() >= 3) depth = form[2].number;
    if (form.size() == 4) max_depth = form[3].number;
    return FitsIn(form, form[1][1], form[1][2], scene, X_TP, tol, true, depth, max_depth);
  }
  throw InputError(form.loc, "cannot evaluate " + form.ToString() +
                                 " on poses (goals support FITS-IN, PARTLY, AND, OR, NOT)");
}

GoalResult EvaluateGoals(const std::vector<sexpr::Node>& goals, const SceneModel& scene,
                         const std::vector<RigidTransform>& X_TP, const GoalTolerance& tol) {
  GoalResult out;
  out.met = true;
  for (const sexpr::Node& g : goals) {
    GoalResult r = EvaluateGoal(g, scene, X_TP, tol);
    out.met = out.met && r.met;
    out.explanation += (out.explanation.empty() ? "" : "; ") + r.explanation;
  }
  return out;
}

}  // namespace lama
