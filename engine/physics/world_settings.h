#pragma once
// The numerical settings of the Bullet world, with the measurements that chose them
// (docs/physics.md has the experiments). Lengths in inches, times in seconds: the physics converts
// to its own scale (physics_units.h) at the boundary.

namespace lama::physics {

struct WorldSettings {
  // Fixed step. At 2 kHz a peg 0.0002 in beyond the 0.0005 in clearance of the piston parts lands
  // on the rim and one within it goes in; at 1 kHz pegs up to 0.0002 in beyond the clearance were
  // pushed in sideways, at 500 Hz all were (docs/physics.md, "step").
  double time_step_s = 1.0 / 2000.0;
  // Gauss-Seidel iterations: the fit's outcome and force readings did not change between 20 and 50
  // (the pin-in-hole contacts are few and exact), so the cheaper end is used.
  int solver_iterations = 30;
  // Collision margin of every shape: 2% of the 0.0005 in radial clearance. Box and cylinder margins
  // lie inside their stated size; convex pieces are shrunk by it, so every shape keeps its size.
  double margin_in = 1e-5;
  // Contacts are created and kept closer than this (Bullet's contact breaking threshold; also the
  // distance beyond which piece pairs are culled before the narrow phase). It covers the travel of
  // one step at the robot's top speed of 1 in/s (0.0005 in) only partly; motions expected to touch
  // run slower (docs/physics.md).
  double contact_threshold_in = 2e-4;
  // Contact points are handed to the solver only when closer than this plus twice the travel of
  // their bodies in one step (the others stay in their manifolds, unsolved): a face of many pieces
  // against a block has a few touching points and a hundred within contact_threshold_in.
  double solver_contact_distance_in = 2e-5;
  // The exact pin-against-hole-face contact (cylinder_face_collision.h) adds points closer than
  // this plus twice the approach of one step, and drops them beyond three times it: a pin resting
  // in a hole then touches two or three faces, not the dozen within contact_threshold_in.
  double exact_contact_threshold_in = 1e-5;
  bool exact_pin_in_hole = true;  // false: Bullet's GJK for every pair (for comparisons)
  // Split-impulse position correction per step for penetrations (no energy is added).
  double contact_erp = 0.8;
  // Error reduction of joints (grips).
  double joint_erp = 0.5;
  double gravity_in_s2 = 386.0886;  // 9.80665 m/s^2
  // Parts at rest sleep (Bullet's deactivation) after this long below the speeds that follow, and
  // wake when something active touches them or the world changes around them. A piston standing on
  // the table then costs nothing; awake, its 500 pieces are culled against the table every step.
  double sleep_after_s = 0.25;
  double sleep_speed_in_s = 0.001;  // in/s
  double sleep_turn_rad_s = 0.01;   // rad/s
};

}  // namespace lama::physics
