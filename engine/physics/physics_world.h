#pragma once
// The Bullet world of a workcell (engine/physics is the only code that includes Bullet; this
// header does not, so callers need no Bullet flags).
//
// Bodies are parts (dynamic, built from their components: solids exact, solids with holes as convex
// pieces, part_pieces.h) and rigid sets of boxes (the table, the vise's pedestal and jaws,
// fixtures, the hand). Every pose and velocity crossing this interface is in the table frame T, in
// inches, radians, newtons, kilograms and seconds; the world converts to Bullet's scale
// (millimetres, physics_units.h) inside. A body's pose is that of its reference frame R: the part
// frame P for a part, the frame given in the BoxBodySpec otherwise; Bullet's centre-of-mass frame
// stays inside.
//
// Contacts of the last step are reported as pairs of (body, component, feature) (contact.h). Grips
// hold one body in another with friction-limited rows, so that a held part slips when the load
// exceeds what grip force and friction hold (thesis V.1.4, V.2.3, Fig 5.9).
//
// Determinism: one thread, a fixed step, deterministic pair ordering; building the same world from
// the same inputs and applying the same forces gives bit-identical trajectories. A world is used
// from one thread at a time, its const calls too (Pose() keeps its last answer).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "engine/geometry/rigid_transform.h"
#include "engine/model/scene_model.h"
#include "engine/physics/contact.h"
#include "engine/physics/world_settings.h"

namespace lama::physics {

enum class BodyKind { kStatic, kKinematic, kDynamic };

struct BoxSpec {
  std::string name;  // "FINGER+", "JAW-", "PEDESTAL", a fixture's name ...
  Eigen::Vector3d size = Eigen::Vector3d::Ones();  // full extents (in)
  RigidTransform X_RB;                             // box center in the body's frame R
  std::string material;
};

struct BoxBodySpec {
  std::string name;  // first part of contact names: "HAND", "VISE", "TABLE", "FIXTURE"
  BodyKind kind = BodyKind::kStatic;
  RigidTransform X_TR;  // initial pose of R in T
  std::vector<BoxSpec> boxes;
  // Dynamic bodies only: mass and principal inertia about the centre of mass, whose position is
  // com_R and whose principal axes are R's.
  double mass_kg = 0.0;
  Eigen::Vector3d com_R = Eigen::Vector3d::Zero();
  Eigen::Vector3d inertia_kg_in2 = Eigen::Vector3d::Zero();
};

struct PartBodyOptions {
  // Polygon sides for cylindrical components: holes get corners below this fraction of their
  // tightest clearance in the scene (the issue: a tenth) ...
  double clearance_fraction = 0.1;
  // ... and other cylinders corners below this (in).
  double outer_corner_gap = 0.001;
};

// Limits of a grip (grip_constraint.h): the held body may slide along the grip frame's y and z and
// turn about its x (the closing direction) when the load exceeds them (thesis Fig 5.9).
struct GripLimits {
  double force_n = 0.0;    // largest force along each of y and z
  double torque_nm = 0.0;  // largest torque about x
};

struct GripState {
  double slip_in = 0.0;   // accumulated slide in the grip plane since the grip was made
  double slip_rad = 0.0;  // accumulated turn about the closing direction
  bool slipping = false;  // a limit was reached in the last step
  Eigen::Vector3d force_on_held_T = Eigen::Vector3d::Zero();  // N, from the holder in the last step
};

using JointId = int;

class PhysicsWorld {
 public:
  // `scene` provides parts, materials and friction; it must outlive the world.
  PhysicsWorld(const SceneModel& scene, const WorldSettings& settings, double friction_scale = 1.0);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  const WorldSettings& settings() const;
  double time_s() const;  // simulated time
  long step_count() const;

  // Adds a part as a dynamic body at X_TP.
  BodyId AddPart(int part_index, const RigidTransform& X_TP, const PartBodyOptions& options = {});
  BodyId AddBoxes(const BoxBodySpec& spec);

  int body_count() const;
  const std::string& body_name(BodyId body) const;
  // The part a body is, or -1.
  int part_of(BodyId body) const;
  BodyKind kind(BodyId body) const;
  // Number of collision pieces of a body (compound children).
  int piece_count(BodyId body) const;

  RigidTransform Pose(BodyId body) const;              // X_TR
  Eigen::Vector3d Velocity(BodyId body) const;         // of R's origin, in/s, in T
  Eigen::Vector3d AngularVelocity(BodyId body) const;  // rad/s, in T
  // Moves a body: a kinematic body moves there during the next step (its velocity follows from
  // the move); static and dynamic bodies are teleported (for set-up).
  void SetPose(BodyId body, const RigidTransform& X_TR);
  // Dynamic <-> kinematic (a part clamped in the vise moves with the jaws).
  void SetKind(BodyId body, BodyKind kind);
  // Multiplies the inertial mass and inertia of a dynamic body, keeping its weight: a light part
  // held in the hand is given the hand's inertia so that the joint between them is well
  // conditioned (docs/physics.md, "inertia").
  void SetInertiaScale(BodyId body, double scale);
  double mass_kg(BodyId body) const;  // true mass
  void SetGravityEnabled(BodyId body, bool enabled);
  // Whether a part may sleep when at rest (WorldSettings::sleep_after_s); true by default.
  void SetSleepAllowed(BodyId body, bool allowed);
  bool asleep(BodyId body) const;
  // Which rotations a dynamic body may make, about T's axes.
  void SetRotationAxes(BodyId body, bool x, bool y, bool z);
  // Moves one box of a box body within it (the fingers as the grip opens).
  void SetBoxPose(BodyId body, int box, const RigidTransform& X_RB);
  // Contacts between two bodies are ignored (a part and the vise's jaws clamping it).
  void SetCollisionEnabled(BodyId a, BodyId b, bool enabled);
  // Contacts between one box of a box body and another body are ignored (a held part and the
  // fingers holding it; the wrist still collides with it).
  void SetBoxCollisionEnabled(BodyId body, int box, BodyId other, bool enabled);

  // Force at the centre of mass and torque, during the next step only (N, N m, in T).
  void ApplyForce(BodyId body, const Eigen::Vector3d& force_n);
  void ApplyTorque(BodyId body, const Eigen::Vector3d& torque_nm);

  // Holds `held` in `holder` at their current relative pose; the grip frame G is X_TG now (x: the
  // closing direction).
  JointId AddGrip(BodyId holder, BodyId held, const RigidTransform& X_TG, const GripLimits& limits);
  void RemoveJoint(JointId joint);
  GripState Grip(JointId joint) const;

  void Step();

  // Work counters, for benchmarks and docs.
  struct Stats {
    int manifolds = 0;         // contact manifolds after the last step
    int points = 0;            // contact points after the last step
    long exact_pairs = 0;      // pin/hole-face pairs solved exactly, since the start
    long gjk_pairs = 0;        // pin/hole-face pairs left to GJK, since the start
    long separated_pairs = 0;  // ... and those spared it: shown beyond any contact
    long piece_pairs = 0;      // pairs of pieces put to the collision filter, since the start
    long pair_lists = 0;  // lists of piece pairs made for two bodies (compound_pair_collision.h)
    long culling_remembered = 0;  // culling answers for such pairs given again from memory
    int awake = 0;   // bodies awake (moving or kinematic, not asleep) after the last step
    int riding = 0;  // parts riding with a carried part now
    // Steps since the start and the wall time spent in them (Step(), the whole of it), all and
    // those that ended with more than kBusyManifolds manifolds: where parts slide in each other's
    // holes (docs/run.md, Speed).
    long steps = 0;
    double step_wall_s = 0.0;
    long busy_steps = 0;
    double busy_wall_s = 0.0;
  };
  static constexpr int kBusyManifolds = 40;
  Stats stats() const;

  // Every contact point of the last step (including speculative ones, distance > 0).
  const std::vector<Contact>& contacts() const;
  // The contacts of the parts riding with a carried part (WorldSettings::ride_with_carrier) as
  // they were when each ride began, carried along with the rider since (their points and normals
  // where it is now, their impulses those of then): they rest there, but are not among contacts()
  // while riding.
  std::vector<Contact> riding_contacts() const;
  bool riding(BodyId body) const;
  // Contacts between two bodies now, without stepping (for set-up checks).
  std::vector<Contact> ContactsBetween(BodyId a, BodyId b) const;
  // "PISTON-ROD/PIN-END-HOLE/SIDE", "HAND/FINGER+/BACK", "TABLE/TOP", ...
  std::string SurfaceName(const SurfaceId& surface) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lama::physics
