#pragma once
// The numerical settings of the Bullet world, with the measurements that chose them
// (docs/physics.md has the experiments). Lengths in inches, times in seconds: the physics converts
// to its own scale (bullet_convert.h) at the boundary.

namespace lama::physics {

struct WorldSettings {
  // Fixed step. At 1/2000 s pegs 1.05 clearances or more off the 0.0005 in fit land on the rim and
  // stay there under the inserting force, the aligned one goes fully on, and a held rod tilts
  // 3e-5 rad in the fingers on landing. At 1/1000 s the aligned peg jammed at the hole's mouth
  // (tight_fit) and landed pegs sank 5e-5 in with 1.2e-4 rad of tilt; 1/4000 s halves the speed for
  // nothing the checks need (bench/physics_fit_study step; docs/physics.md).
  double time_step_s = 1.0 / 2000.0;
  // Gauss-Seidel iterations: 10 and 20 let a landed rod tilt 2e-4 and 7e-5 rad in the fingers, 30
  // 2.3e-5, 60 6e-6 at 25% more cost; outcomes of the checks are the same from 10 to 60. Static
  // friction needs more: a piston hanging on a clamped pin by one boss (tilted 0.008 rad by the
  // clearance) crept along it 0.0016 in/s at 30, 0.0006 at 60 and settled within 0.0003 in at
  // 100, which costs 1.75x the time of 30 on the piston-on-pin run (tests/physics
  // PhysicsWorldTest.APistonHangingOnAPinStaysPut). On a boss 0.06 in thick (tilted 0.016 rad) it
  // still creeps 0.004 in/s at 100 and 0.002 at 200; it settles at 400.
  int solver_iterations = 100;
  // ... but they stop early once an iteration changes no velocity by more than this: in free
  // motion a grip and a few resting contacts converge in a few iterations, and the rest of the 100
  // cost 15% of a piston run's wall time. 4e-9 in/s is a hundred-thousandth of the slowest creep
  // measured above (0.0006 in/s); where parts slide on each other the iterations never get there
  // (docs/run.md).
  double solver_converged_in_s = 4e-9;
  // Collision margin of every shape: 0.4% of the 0.0005 in radial clearance. Box and cylinder
  // margins lie inside their stated size; convex pieces are shrunk by it, so every shape keeps its
  // size. Margins round the edges: with 1e-5 in (2%) a peg 1.05 clearances off landed on the rim
  // and was then pushed in over the rounded edges, with 2e-6 and 1e-6 it stayed.
  double margin_in = 2e-6;
  // Contacts are created and kept closer than this plus what the two bodies can close in a step
  // and a half (Bullet's contact breaking threshold, set per pair every step; also the distance
  // beyond which piece pairs are culled before the narrow phase).
  double contact_threshold_in = 2e-4;
  // The fastest relative motion of two bodies the world is sized for: pieces' bounding boxes are
  // grown by the contact threshold plus three steps at this speed, so that contacts approaching at
  // up to it are made before they are reached (the robot's axes top out at 1 in/s).
  double max_speed_in_s = 2.0;
  // Contact points are handed to the solver only when closer than this plus twice the travel of
  // their bodies in one step (the others stay in their manifolds, unsolved): a face of many pieces
  // against a block has a few touching points and a hundred within contact_threshold_in.
  double solver_contact_distance_in = 2e-5;
  // The exact pin-against-hole-face contact (cylinder_face_collision.h) adds points closer than
  // this plus twice the approach of one step, and drops them beyond three times it: a pin resting
  // in a hole then touches one face, or two where it lies on the corner between them, not the
  // dozen within contact_threshold_in. Pressed on the middle of a face of a 92-sided hole it is
  // 1.2e-6 in clear of the faces beside it: with 1e-5 five faces had points, among which the
  // solver shared what a true bore carries on one line (docs/physics.md).
  double exact_contact_threshold_in = 5e-7;
  bool exact_pin_in_hole = true;  // false: Bullet's GJK for every pair (for comparisons)
  // Where the pin's line leaves a hole face at an edge (the hole's mouth), a penetration up to this
  // still counts as the pin inside the hole; deeper, its tip may be on the rim and GJK decides.
  double exact_edge_tolerance_in = 2e-5;
  // Two bodies (compounds of their pieces or boxes) keep the list of their pieces' pairs whose
  // boxes come within this of each other while they move less than it relative to each other
  // (compound_pair_collision.h); 0: Bullet's walk of both trees every step.
  double pair_list_skin_in = 0.005;
  // The culling of those pairs (collision_hooks.h) is remembered, pair by pair, while what has
  // changed since cannot change its answer (compound_pair_collision.h: CullHolds); false: worked
  // out for every pair at every step (for comparisons: the same answers).
  bool remember_culling = true;
  // Split-impulse position correction per step for penetrations (no energy is added).
  double contact_erp = 0.8;
  // The share of the split impulse's rotation that is applied. Bullet's default 0.1 applies the
  // whole of its translation and a tenth of its rotation: a part pressed at two points (a piston
  // hanging on a pin by one boss) is then turned back a little about its centre of mass each step
  // and turned forward about the contacts by the dynamics, and walks along the pin, 0.01 in/s. The
  // whole correction leaves no such ratchet.
  double split_impulse_turn_erp = 1.0;
  // ... except for a part held by the fingers: the split impulse ignores the grip's joint, so the
  // whole rotation would turn the part in the fingers each step, against the grip (with it, the
  // collar of scenarios/collar_on_shaft.yaml snagged on the shaft's rim during MATE).
  double held_split_impulse_turn_erp = 0.1;
  // Error reduction of joints (grips).
  double joint_erp = 0.5;
  double gravity_in_s2 = 386.0886;  // 9.80665 m/s^2
  // Parts at rest sleep (Bullet's deactivation) after this long below the speeds that follow, and
  // wake when something active touches them or the world changes around them. A piston standing on
  // the table then costs nothing; awake, its 291 pieces are culled against the table every step.
  double sleep_after_s = 0.25;
  double sleep_speed_in_s = 0.001;  // in/s
  double sleep_turn_rad_s = 0.01;   // rad/s
  // ... and so do parts that stay within this distance and turn of one pose for sleep_after_s,
  // whatever their speed: static friction as a real part has it. A piston wedged on a clamped pin
  // by one boss 0.06 in thick is rocked there by the solver, +-0.001 in at up to 0.2 in/s, and
  // walks along the pin 0.004 in/s (0.06 in while the rod is fetched); a real one stays put.
  double rest_distance_in = 0.003;  // 0: off
  double rest_turn_rad = 0.01;
  // A part that touches only a part held in the hand or clamped in the vise (or what rides on it,
  // or the hand holding it) and stays within rest_distance_in and rest_turn_rad of one pose
  // relative to it for sleep_after_s rides with it, joined rigidly, as static friction holds it,
  // and does not collide with it (nor with the hand holding it), until anything of the group
  // touches something else, the grip lets go, the part is moved or the joint pulls it (beyond its
  // weight and the weight of the free parts resting on it) harder than the scene's least friction
  // coefficient times its weight. A rod hanging on a pin in a carried piston then costs a joint,
  // not 300 manifolds of pieces touching.
  bool ride_with_carrier = true;
  // ... and its joint is solved in the first this many of the solver's iterations only. It stands
  // for static friction between resting parts, and a rider keeps its place on its carrier within
  // 1e-4 in over a carry with 10 as with 100 (PhysicsWorldTest.APartRestingOnAHeldPartRidesWithIt).
  // With all 100, the chain of the carried assembly (hand, grip, piston, pin, rod) never met the
  // convergence test above, and carrying it cost 36 us a step; with 10, 15 us.
  int ride_solver_iterations = 10;
  // A ride ends when its joint pulls the rider harder than friction could hold it (see
  // ride_with_carrier), judged on the pull averaged over this long. As a block is set down on a
  // riding block, the rider's joint (solved in those 10 iterations) pulls 0.14, 0.33, 0.07 and
  // 0.11 of its weight beyond the load in its first four steps, and below 0.01 from the seventh:
  // a solver transient, not a shake; averaged over 5 ms it stays under 0.07 (the scene's friction
  // is 0.3; PhysicsWorldTest.APartRestingOnARiderWaitsOnItWithoutShakingItLoose). The shakes the
  // rule is for last tens of ms: the jerk of ARiderShakenHarderThanFrictionHoldsLetsGo is beyond
  // friction for 34 ms at each end.
  double shake_window_s = 0.005;
};

}  // namespace lama::physics
