#include "cli/pickplace_io.h"

#include <fmt/format.h>

#include "cli/output.h"
#include "engine/common/error.h"
#include "engine/common/text.h"
#include "engine/common/units.h"
#include "engine/model/loader.h"

namespace lama::cli {

Scenario LoadPickPlaceScenario(const std::string& file, const std::string& part_name, int* part) {
  AnyModel model = LoadAny(file);
  auto* scenario = std::get_if<Scenario>(&model);
  if (scenario == nullptr) {
    throw InputError({file, 0, 0},
                     "expected a scenario (it names the scene and the robot whose hand grasps)");
  }
  *part = scenario->scene.FindPart(ToUpper(part_name));
  if (*part < 0) {
    std::string known;
    for (const Part& p : scenario->scene.parts) known += (known.empty() ? "" : ", ") + p.name;
    throw InputError({"--part", 0, 0},
                     "unknown part " + part_name + " (the scene has " + known + ")");
  }
  if (scenario->scene.PlacementOf(*part) == nullptr) {
    throw InputError({"--part", 0, 0}, "part " + part_name + " is not placed in the scene");
  }
  return std::move(*scenario);
}

nlohmann::json Box2Json(const spatial::Box2& b, bool polar) {
  if (polar) {
    return {{"theta_deg", {ToDegrees(b.lo.x()), ToDegrees(b.hi.x())}},
            {"t", {b.lo.y() + 0.0, b.hi.y() + 0.0}}};
  }
  return {{"x", {b.lo.x() + 0.0, b.hi.x() + 0.0}}, {"y", {b.lo.y() + 0.0, b.hi.y() + 0.0}}};
}

std::string Box2Text(const spatial::Box2& b, const pickplace::Gset& g) {
  if (pickplace::IsLinear(g.kind)) {
    return fmt::format("x [{:.4g}, {:.4g}] y [{:.4g}, {:.4g}]", b.lo.x() + 0.0, b.hi.x() + 0.0,
                       b.lo.y() + 0.0, b.hi.y() + 0.0);
  }
  return fmt::format("theta [{:.4g}, {:.4g}] deg {} [{:.4g}, {:.4g}]", ToDegrees(b.lo.x()) + 0.0,
                     ToDegrees(b.hi.x()) + 0.0, g.kind == pickplace::GsetKind::kPgset2 ? "r" : "z",
                     b.lo.y() + 0.0, b.hi.y() + 0.0);
}

namespace {
nlohmann::json SetJson(const spatial::BoxSet2& s, bool polar) {
  nlohmann::json arr = nlohmann::json::array();
  for (const spatial::Box2& b : s.boxes()) arr.push_back(Box2Json(b, polar));
  return arr;
}
}  // namespace

nlohmann::json GsetJson(const pickplace::PrunedGset& g) {
  const bool polar = !pickplace::IsLinear(g.gset.kind);
  nlohmann::json blocked = nlohmann::json::array();
  for (const pickplace::Blocker& b : g.blocked_by) {
    blocked.push_back({{"object", b.object},
                       {"solid", b.solid},
                       {"hand", b.hand_piece},
                       {"removed", Box2Json(b.removed, polar)}});
  }
  return {{"component", g.gset.component_name},
          {"kind", std::string(pickplace::ToString(g.gset.kind))},
          {"side", g.gset.side},
          {"accessible", g.accessible},
          {"status", std::string(pickplace::ToString(g.status()))},
          {"reason", g.reason},
          {"coords", g.gset.coords()},
          {"frame_P", PoseToJson(g.gset.X_PL)},
          {"opening", pickplace::Opening(g.gset)},
          {"full_ranges", SetJson(g.gset.range, polar)},
          {"ranges", SetJson(g.legal, polar)},
          {"legal_area", g.LegalArea()},
          {"blocked_by", blocked},
          {"intersection_stats", StatsJson(g.stats)}};
}

nlohmann::json GraspChoiceJson(const pickplace::GraspChoice& c) {
  return {{"component", c.gset.gset.component_name},
          {"kind", std::string(pickplace::ToString(c.gset.gset.kind))},
          {"side", c.gset.gset.side},
          {"u", {c.u.x(), c.u.y()}},
          {"hand_pose_T", PoseToJson(c.X_WH)},
          {"hand_in_part", PoseToJson(c.X_PH)},
          {"opening", c.opening},
          {"legal_area", c.area},
          {"distance_to_cg", c.distance_to_cg},
          {"why", c.why}};
}

nlohmann::json StatsJson(const spatial::IntersectionStats& s) {
  return {{"queries", s.queries},
          {"bvh_nodes_visited", s.bvh_nodes_visited},
          {"pair_tests", s.pair_tests},
          {"volumes_found", s.volumes_found}};
}

}  // namespace lama::cli
