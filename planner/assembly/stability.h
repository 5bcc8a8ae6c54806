#pragma once
// Stability by physics (thesis VI.2, Fig 6.2; VI.3 question (7)): "which orientations of the
// piston on the pin are stable at each vise orientation". The thesis wanted to ask the user; here
// the configuration is settled in the Bullet world (engine/physics) and the turn is measured.
//
// The pin is a kinematic body with its axis along the vise's x at the vise angle (as clamped); the
// holed part is put on it with its hole on the pin's axis, in the orientation the hand holds it
// (its start orientation turned about the vertical), rolled about the pin by `roll`, and left to
// gravity for `seconds`.

#include <string>

#include "engine/model/scene_model.h"
#include "planner/assembly/planner.h"

namespace lama::assembly {

struct SettleQuery {
  int peg_part = -1;
  int peg_comp = 0;
  int hole_part = -1;
  int hole_comp = -1;
  double vise_angle = 0.0;  // rad: 0 the pin horizontal, -pi/2 pointing up
  double roll = 0.0;        // rad, about the pin's axis, from the orientation as held
  double seconds = 0.3;     // simulated
  // Scales every friction coefficient. 0 by default: a part balanced over the pin can be held there
  // by friction alone (the ENYA piston crown up, tilted 5 deg, stays on the oiled pin at mu 0.15;
  // tests/assembly/stability_test.cc), a balance the first jolt undoes. Without friction the
  // part stays only where the thesis's rule (VI.2) has it stay: center of mass below the pin.
  double friction_scale = 0.0;
};

struct SettleResult {
  double turn_rad = 0.0;  // how far the holed part turned about the pin's axis
  double slide_in = 0.0;  // how far it moved along the pin's axis
  double seconds = 0.0;   // simulated
  long steps = 0;
  std::string ToString() const;
};

// X_WP of the holed part as held (start orientation turned about z to line its hole up with the
// pin), rolled by query.roll, with the hole's center on the pin's center.
SettleResult SettleOnPin(const SceneModel& scene, const SettleQuery& query);

// PlanOptions::settle backed by SettleOnPin (the scene must outlive the function).
SettleFn BulletSettle(const SceneModel& scene, double seconds = 0.3);

}  // namespace lama::assembly
