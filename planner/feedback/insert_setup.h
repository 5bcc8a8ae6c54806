#pragma once
// The situation of a peg-in-hole operation before its strategy is simulated (thesis V.1.2, V.4):
// which object is the peg and which the hole, which of them the hand holds, where they are, how
// uncertain that is (V.2.1), and the strategy's REFERENCE frame R in which the motions are written.
//
// The REFERENCE of PEG-IN-HOLE is (ALIGNED&CENTERED (REFERENCE X) (HOLE FRONT)): R's x lies along
// the axis of the fit, pointing the way the held object must travel to go onto (or into) the
// fixed one; "the current system always tries to line up unspecified degrees of freedom in the
// reference with global axes" (V.4), so R's z is T's z and R's y = z x x. The prototype restricts R
// to rotations that are multiples of pi/2 (V.1.3); a fit whose axis is not along T's x or y is
// refused. R's origin is placed so that the hand's LLAMA position readings are the held feature's
// center relative to the fixed one's mating face: the numbers of the generated program then read
// as distances between the two features.

#include <optional>
#include <string>

#include "engine/geometry/rigid_transform.h"
#include "engine/model/scenario.h"
#include "engine/spatial/world.h"

namespace lama::feedback {

// One cylinder (a solid or a hole) of a part, at its nominal pose.
struct CylinderFeature {
  int part = -1;       // scene part index
  int component = -1;  // index in the part
  std::string part_name;
  std::string component_name;
  double radius = 0.0;  // in
  double length = 0.0;  // in
  RigidTransform X_WC;  // the component's frame (its z is the axis), nominal
};

// Uncertainty of the held object relative to the fixed one (V.2.1), as bounds in R's axes: the sum
// of both placements' declared uncertainty and the robot's positioning accuracy.
struct RelativeUncertainty {
  double lateral = 0.0;   // in, along R's x and y (T's xy plane)
  double vertical = 0.0;  // in, along R's z
  double angle = 0.0;     // rad, about R's z
  // in, along R's x alone once a contact along x has measured it (the landing); < 0: `lateral`.
  double approach = -1.0;
  double along_x() const { return approach >= 0 ? approach : lateral; }
  // in: how far the fixed part's turn within its placement's angle swings its mating end sideways
  // (arm from the part's origin x sin(angle)). Not part of `lateral`: the shift and the landing
  // find the end where it is; the sideways contacts after them are met that much off the nominal.
  double fixed_swing = 0.0;
  // in, along R's x: where each part sits in its holder (the moving one in the hand, the fixed one
  // in the vise or on the table), from its placement's uncertainty. A landing measures the moving
  // part against the fixed one, not either against the world: what a contact with anything else
  // after it is met off the nominal by, with the x axis's accuracy.
  double moving_along = 0.0;
  double fixed_along = 0.0;
  std::string explanation;
};

struct InsertSetup {
  CylinderFeature peg;
  CylinderFeature hole;
  bool hole_in_hand = true;  // the hand holds the hole's part (the rod onto the pin); else the peg
  int held_part = -1;
  int fixed_part = -1;
  // The fixed object's mating face center and the approach direction (R's x) in W.
  Eigen::Vector3d p_W_face = Eigen::Vector3d::Zero();
  Eigen::Vector3d approach_W = Eigen::Vector3d::UnitX();
  double yaw = 0.0;         // R's rotation about T's z (a multiple of pi/2)
  RigidTransform X_WR;      // R: origin at the face center, x the approach
  RigidTransform X_WLocal;  // LOCAL-REF: R moved so hand readings = moving center - face
  RigidTransform X_WH;      // the hand at the start (nominal)
  Eigen::Vector3d p_R_start = Eigen::Vector3d::Zero();  // the moving feature's center in R
  double r_start = 0.0;  // the hand's RPOS in LOCAL-REF at the start (rad)
  RelativeUncertainty uncertainty;
  double radial_clearance = 0.0;  // hole radius - peg radius (in)

  // The moving feature's mating end: +1 if its TOP (C's +z) faces the fixed object, else -1.
  int moving_end = 1;
  const CylinderFeature& moving() const { return hole_in_hand ? hole : peg; }
  const CylinderFeature& fixed() const { return hole_in_hand ? peg : hole; }
};

// [PART] or [PART COMPONENT] naming a cylinder (want_hole false) or a cylinder-hole ([PART
// COMPONENT] may name the solid around a hole: its hole), at `poses`. Bad references are
// InputErrors at their location.
CylinderFeature ResolveCylinder(const SceneModel& scene, const spatial::ScenePoses& poses,
                                const sexpr::Node& ref, bool want_hole);

// The bound of `pl`'s position uncertainty along the horizontal unit direction `d_W` (W), at
// `poses`: for a part held in the hand or clamped in the vise, `across` along the holder's closing
// direction and `along` along its other axis where they are set (PlacementUncertainty::Toward);
// elsewhere, and for a part on the table (or on another part), `position_radius`.
double PlacementToward(const SceneModel& scene, const spatial::ScenePoses& poses,
                       const Placement& pl, const Eigen::Vector3d& d_W);

// Resolves `peg_ref` ([PART] or [PART COMPONENT], a cylinder) and `hole_ref` (a cylinder-hole) in
// the scenario's scene at its nominal poses. Exactly one of the two parts must be held by the hand
// (placed in HAND). Bad references are InputErrors at their location.
InsertSetup ResolveInsert(const Scenario& scenario, const sexpr::Node& peg_ref,
                          const sexpr::Node& hole_ref);

// How hard `part` resists a push along `pin`'s axis when it hangs on that horizontal pin by one of
// its holes and nothing else holds it (not in the vise, not in the hand): friction on the pin
// only. Its weight W, off by d along the axis from the middle of the length t the pin fills of the
// hole, tilts it by the clearance onto two edge contacts, pressed W d / t each beside W / 2: it
// slides under mu W (1 + 2 d / t). nullopt when the part does not hang on the pin that way.
struct SlidingResistance {
  double force_n = 0.0;
  std::string explanation;
};
// How `part` hangs on a horizontal pin clamped in the vise by one of its holes: its weight, off
// the length t the pin bears on in the hole's bores (not where the hole crosses a cavity of the
// part, InnerMouths), turns it down by the clearance until the bores bear on the pin at two edges:
// by 2 (R - r) / t. nullopt when the part hangs on no clamped pin that way.
struct HangingTilt {
  double angle = 0.0;  // rad
  std::string explanation;
};
std::optional<HangingTilt> TiltOnClampedPin(const SceneModel& scene, int part);

std::optional<SlidingResistance> HangingResistance(const Scenario& scenario, int part,
                                                   const CylinderFeature& pin);

}  // namespace lama::feedback
