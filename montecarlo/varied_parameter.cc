#include "montecarlo/varied_parameter.h"

#include <fmt/format.h>

#include <limits>

#include "engine/common/error.h"
#include "engine/common/text.h"
#include "engine/constraints/goal.h"

namespace lama::montecarlo {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const std::vector<ParameterSpec>& Fixed() {
  static const std::vector<ParameterSpec> specs = {
      {"accuracy", "in", {0.0, kInf, false}, false},
      {"force-noise", "N", {0.0, kInf, false}, false},
      {"force-bias", "N", {0.0, kInf, false}, false},
      {"clearance", "in", {0.0, kInf, true}, true},
      {"friction", "x", {0.0, kInf, false}, false},
      {"grip", "x", {0.0, kInf, true}, false},
      {"placement", "x", {0.0, kInf, false}, false},
  };
  return specs;
}

// "offset.PART.x" -> (PART, 0); nothing when the name is not an offset.
std::optional<std::pair<std::string, int>> OffsetName(const std::string& lower) {
  if (!lower.starts_with("offset.")) return std::nullopt;
  const std::size_t dot = lower.rfind('.');
  if (dot <= 7 || dot + 2 != lower.size()) return std::nullopt;
  const char axis = lower[dot + 1];
  if (axis < 'x' || axis > 'z') return std::nullopt;
  return std::make_pair(ToUpper(lower.substr(7, dot - 7)), axis - 'x');
}

}  // namespace

std::string KnownParameterNames() {
  std::string s;
  for (const ParameterSpec& p : Fixed()) s += p.name + ", ";
  return s + "offset.PART.x|y|z";
}

ParameterSpec FindParameter(const std::string& name, const Scenario& scenario,
                            const SourceLocation& where) {
  const std::string lower = ToLower(Trim(name));
  for (const ParameterSpec& p : Fixed()) {
    if (p.name != lower) continue;
    if (p.name == "clearance" && GoalFits(scenario.goal, scenario.scene).empty()) {
      throw InputError(where, "clearance: the scenario " + scenario.file +
                                  " has no FITS-IN goal whose fit it could change");
    }
    return p;
  }
  if (const auto offset = OffsetName(lower)) {
    if (scenario.scene.FindPart(offset->first) < 0) {
      throw InputError(where, "'" + name + "': the scene has no part " + offset->first);
    }
    return ParameterSpec{lower, "in", {-kInf, kInf, false}, false};
  }
  throw InputError(where, "unknown parameter '" + name + "' (" + KnownParameterNames() + ")");
}

void TrialWorld::Configure(SimulationOptions* options) const {
  options->friction_scale *= friction_scale;
  options->grip_scale *= grip_scale;
  for (const PartOffsetFault& f : offsets) options->part_offsets.push_back(f);
}

TrialWorld MakeTrialWorld(const std::shared_ptr<const Scenario>& base,
                          const ParameterValues& values) {
  TrialWorld world;
  std::shared_ptr<Scenario> changed;
  auto scenario = [&]() -> Scenario& {
    if (!changed) changed = std::make_shared<Scenario>(*base);
    return *changed;
  };
  for (const auto& [name, v] : values) {
    if (name == "accuracy") {
      for (Axis a : {Axis::kX, Axis::kY, Axis::kZ}) scenario().robot.axis(a).accuracy = v;
    } else if (name == "force-noise") {
      scenario().robot.sensor.force_noise_sigma_n = v;
    } else if (name == "force-bias") {
      scenario().robot.sensor.force_bias_n = v;
    } else if (name == "clearance") {
      // The hole grows or shrinks around the peg, not the peg inside the hole: a peg held in the
      // vise stays clamped (the vise's opening is the peg's diameter, scenes/rod_over_pin.yaml).
      Scenario& s = scenario();
      for (const GoalFit& fit : GoalFits(s.goal, s.scene)) {
        const double peg = s.scene.part(fit.peg_part).component(fit.peg_component).primitive.radius;
        Part& host = s.scene.parts[static_cast<std::size_t>(fit.hole_part)];
        Primitive& hole = host.components[static_cast<std::size_t>(fit.hole_component)].primitive;
        hole.radius = peg + v;
        const Component& hole_c = host.components[static_cast<std::size_t>(fit.hole_component)];
        std::string bad = hole.Validate();
        if (bad.empty() && hole_c.parent >= 0) {
          bad = HoleOutsideHost(hole_c, host.components[static_cast<std::size_t>(hole_c.parent)]);
        }
        if (!bad.empty()) {
          throw InputError(
              SourceLocation{"--vary"},
              fmt::format("clearance {} in: the hole of radius {} in: {}", v, hole.radius, bad));
        }
      }
    } else if (name == "friction") {
      world.friction_scale *= v;
    } else if (name == "grip") {
      world.grip_scale *= v;
    } else if (name == "placement") {
      for (Placement& p : scenario().scene.placements) {
        p.uncertainty.position_radius *= v;
        p.uncertainty.z *= v;
        p.uncertainty.angle *= v;
      }
    } else if (const auto offset = OffsetName(name)) {
      PartOffsetFault* f = nullptr;
      for (PartOffsetFault& existing : world.offsets) {
        if (existing.part == offset->first) f = &existing;
      }
      if (f == nullptr) {
        world.offsets.push_back(
            PartOffsetFault{offset->first, Eigen::Vector3d::Zero(), 0.0, "--vary"});
        f = &world.offsets.back();
      }
      f->offset_T[offset->second] += v;
    } else {
      throw InternalError("MakeTrialWorld: unchecked parameter " + name);
    }
  }
  world.scenario = changed ? std::shared_ptr<const Scenario>(changed) : base;
  return world;
}

}  // namespace lama::montecarlo
