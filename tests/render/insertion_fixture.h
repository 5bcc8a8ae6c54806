#pragma once
// A fixed, scripted scene shared by the render tests and the benchmark: the rod-on-pin insertion
// of scenarios/rod_on_pin.yaml (thesis V.4 without the piston), moved kinematically. The hand
// slides the rod's small-end hole along -x onto the pin clamped in the vise; wrist forces, a
// statement and contact markers are made up to exercise the overlays. No physics: the same time
// gives the same snapshot.

#include <string>

#include "engine/model/loader.h"
#include "renders/snapshot.h"

namespace lama::render::testing {

struct InsertionFixture {
  Scenario scenario = LoadScenario(std::string(LAMA_SOURCE_DIR) + "/scenarios/rod_on_pin.yaml");
  int rod = scenario.scene.FindPart("PISTON-ROD");
  int pin = scenario.scene.FindPart("PISTON-PIN");
  double travel_in = 0.30;  // hand motion along -x over `duration_s`
  double duration_s = 1.0;

  // The state at time `t_s` (clamped to [0, duration_s]).
  RenderSnapshot At(double t_s) const {
    const SceneModel& scene = scenario.scene;
    RenderSnapshot s = InitialSnapshot(scene, &scenario.robot);
    const double u = std::clamp(t_s / duration_s, 0.0, 1.0);
    s.time_s = t_s;
    s.axes[static_cast<std::size_t>(Axis::kX)] -= travel_in * u;
    const Placement* in_hand = scene.PlacementOf(rod);
    s.parts[static_cast<std::size_t>(rod)].X_TP = HandPose(s.axes) * in_hand->X_FP;
    // The pin's tip: where the insertion happens, and the close-up's focus.
    const RigidTransform& X_T_pin = s.parts[static_cast<std::size_t>(pin)].X_TP;
    const Eigen::Vector3d tip_T = X_T_pin * Eigen::Vector3d(0, 0, 0.275);
    s.focus_T = tip_T;
    s.forces = ForceReading{-0.8 * u, 0.05, 0.3 - 0.6 * u, 0.002};
    s.statement = "(MOVE X (- (HERE X) 0.30) WITH (XFORCE > \"detect-contact\"))";
    s.contacts.push_back({tip_T + Eigen::Vector3d(0, 0, 0.0805), ContactMarker::Kind::kPredicted});
    if (u > 0.5) {
      s.contacts.push_back(
          {tip_T + Eigen::Vector3d(-0.01, 0, 0.08), ContactMarker::Kind::kObserved});
    }
    return s;
  }
};

}  // namespace lama::render::testing
