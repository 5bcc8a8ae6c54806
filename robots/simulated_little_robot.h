#pragma once
// The Little Robot of thesis I.1 and Fig 1.2 simulated in Bullet (engine/physics), behind the Robot
// interface the LLAMA runtime drives (robot.h).
//
// Axes. x, y, z, rz move a carriage: a set-point in the table frame that each axis's servo moves
// along a trapezoidal profile (position goals) or by admittance (force servos of dependent motions,
// V.1.3). The hand (wrist and fingers, Fig 4.7) is a dynamic body coupled to the carriage by the
// force sensor's compliance - a stiff spring and damper in x, y, z and about z, with the hand's
// tilt held rigidly - so the hand stops against what it touches and the spring's force is what the
// wrist feels. The servo's thrust is limited to the sensor's range: a blocked axis stalls there
// and the motion ends by TIME (V.3.2). g closes or opens the fingers; closing on a part, they stop
// when both touch it (the grip force is reached) and a grip joint holds the part with the limits
// friction gives (the part slips beyond them, Fig 5.9). vry turns and vg closes the vise's jaws;
// a part the jaws close on is clamped and moves with them.
//
// What the controller sees (robot.h): axis readings are the hand's (and vise's) true positions
// less the run's hidden positioning error, quantized to the axis resolution; forces are the
// spring's force plus the sensor noise (sensor_noise.h). Commands are quantized to the resolution.
// Ground truth (true poses, contacts as feature pairs, snapshots) is for validation and rendering.
//
// Randomness: one seed; separate streams for the positioning errors, the placement uncertainty and
// the sensor (random_streams.h). The same seed and the same motion requests give bit-identical
// readings.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/model/scenario.h"
#include "engine/physics/physics_world.h"
#include "robots/robot.h"
#include "robots/world_snapshot.h"

namespace lama {

// A fault (issue #9): the part's true initial pose is moved by `offset_T` (in) and turned by
// `angle_z` (rad, about T's z through the part frame's origin), beyond its declared uncertainty.
struct PartOffsetFault {
  std::string part;  // name or alias, as in the scene
  Eigen::Vector3d offset_T = Eigen::Vector3d::Zero();
  double angle_z = 0.0;
  std::string option = "--inject";  // where it was asked for, for messages (montecarlo: --vary)
};

struct SimulationOptions {
  std::uint64_t seed = 1;
  // All noise and error at once; false turns off the three below (quantization to the axis
  // resolution and the sensor quantum stays: it is the instrument, not noise).
  bool noise = true;
  bool positioning_error = true;      // per-run error per axis within its `accuracy`
  bool placement_uncertainty = true;  // true poses sampled within each placement's ranges
  bool sensor_noise = true;           // gaussian noise and per-run bias on the wrist readings

  physics::WorldSettings world;  // step, margins, solver (engine/physics/world_settings.h)

  // Faults, invisible to the controller.
  std::vector<PartOffsetFault> part_offsets;
  std::vector<std::string> missing_parts;  // names or aliases of parts left out of the world
  double grip_scale = 1.0;                 // multiplies the hand's grip force
  double friction_scale = 1.0;             // multiplies every friction coefficient

  // Snapshots for rendering: called every `snapshot_every_steps` physics steps (0: never).
  int snapshot_every_steps = 0;
  std::function<void(const WorldSnapshot&)> on_snapshot;

  // The simulated hand and wrist [chosen, docs/physics.md]. The hand below the sensor is given
  // this mass (kg) and inertia about z (kg in^2); a held part lighter than the hand is given the
  // hand's inertia (its weight unchanged), which keeps the grip joint well conditioned. Inertial
  // forces on the wrist stay below the sensor's noise at the axes' accelerations.
  double hand_mass_kg = 0.1;
  bool scale_held_inertia = true;  // false: a held part keeps its own inertia (for comparison)
  double hand_inertia_z_kg_in2 = 0.124;
  // The sensor's compliance: its natural frequency with the hand's mass, as a fraction of the
  // step rate (omega * dt); critically damped. 0.3 keeps the explicit spring stable and accurate.
  double wrist_omega_dt = 0.3;
  // Force servos (dependent motions): the carriage moves at gain * (desired - read) force, a
  // closed-loop time constant of `servo_time_constant_s` against a rigid obstacle.
  double servo_time_constant_s = 0.02;
  // `=` force tests hold within these (N, N m).
  double equal_tolerance_n = 0.05;
  double equal_tolerance_nm = 0.002;
  // Longest motion (simulated s) before it is ended by TIME whatever happens.
  double max_motion_s = 60.0;
};

// What the hand holds (ground truth).
struct GripStatus {
  int part = -1;          // scene part index held in the hand, or -1
  double width_in = 0.0;  // finger gap when the grip was made
  double slip_in = 0.0;   // slide in the fingers since then
  double slip_rad = 0.0;  // turn about the closing direction since then
  RigidTransform X_HP;    // the part's pose in the hand now (true)
  RigidTransform X_HP_at_grip;
  // The grip's limits (V.2.3, Fig 5.9): friction along the finger faces (N) and about the closing
  // direction (N m), the latter acting about `center_H`, the centre of the finger contact patch.
  double force_limit_n = 0.0;
  double torque_limit_nm = 0.0;
  Eigen::Vector3d center_H = Eigen::Vector3d::Zero();
};

class SimulatedLittleRobot : public Robot, public GroundTruth {
 public:
  // Use MakeSimulatedLittleRobot.
  SimulatedLittleRobot(const Scenario& scenario, const SimulationOptions& options);
  ~SimulatedLittleRobot() override;

  // Robot
  const RobotModel& model() const override { return robot_; }
  MotionResult Move(const MotionRequest& request) override;
  AxisValues ReadAxes() const override;
  ForceReading ReadForces() override { return reading_; }
  double TimeSeconds() const override;
  const GroundTruth* ground_truth() const override { return this; }

  // GroundTruth
  std::vector<RigidTransform> PartPoses() const override;
  std::vector<ObservedContact> LastMotionContacts() const override;

  // Simulator-only ground truth and controls (never for a LLAMA program).
  AxisValues TrueAxes() const;
  ForceReading TrueForces() const { return true_forces_; }
  ForceReading sensor_bias() const;
  AxisValues positioning_errors() const { return errors_; }
  bool PartPresent(int part) const;
  GripStatus Grip() const;
  int ClampedPart() const { return clamped_part_; }  // in the vise, or -1
  RigidTransform HandPose() const;                   // X_TH, true
  WorldSnapshot Snapshot() const;
  // Steps with every axis holding its position (settling, tests).
  void Hold(double seconds);
  const physics::PhysicsWorld& world() const { return *world_; }
  const SceneModel& scene() const { return scene_; }
  const SimulationOptions& options() const { return options_; }
  long steps() const;
  // The wrist spring's stiffness (N/in) and the force servo's gain (in/s per N).
  double wrist_stiffness_n_per_in() const { return k_lin_; }

 private:
  struct Motion;
  void BuildWorld();
  void Step(Motion* motion);
  void UpdateCarriage(Motion* motion);
  void UpdateGrip(Motion* motion);
  void UpdateVise(Motion* motion);
  void ApplyWristSpring();
  ForceReading WristForce() const;
  void RecordContacts(Motion* motion);
  void ValidateRequest(const MotionRequest& request) const;
  double Reading(Axis axis) const;  // unquantized controller reading
  void GripPart(int part, double width);
  void ReleaseGrip();
  void ClampPart(int part);
  void ReleaseClamp();
  RigidTransform CarriagePose() const;
  void CheckOffsetPartsAreClear() const;  // X_TH of the carriage

  SceneModel scene_;
  RobotModel robot_;
  SimulationOptions options_;
  std::unique_ptr<physics::PhysicsWorld> world_;
  std::unique_ptr<class SensorNoise> noise_;

  // Bodies.
  physics::BodyId hand_ = -1;
  physics::BodyId vise_ = -1;                 // the jaws (kinematic); -1 without a vise
  std::vector<physics::BodyId> part_bodies_;  // by scene part index; -1 when missing
  std::vector<physics::BodyId> static_bodies_;

  // Axis state. cmd_: what the servo is commanded to (controller coordinates); errors_: the hidden
  // positioning error, true = cmd + error.
  AxisValues cmd_{};
  AxisValues errors_{};
  AxisValues carriage_true_{};  // x, y, z, rz of the carriage (true), after the thrust limit
  AxisValues carriage_prev_{};
  double g_true_ = 0.0;
  double vry_true_ = 0.0;
  double vg_true_ = 0.0;

  // Wrist.
  double k_lin_ = 0.0;  // N/in
  double c_lin_ = 0.0;  // N/(in/s)
  double k_rot_ = 0.0;  // N m/rad
  double c_rot_ = 0.0;  // N m/(rad/s)
  ForceReading true_forces_;
  ForceReading reading_;

  // Grip and clamp.
  int held_part_ = -1;
  physics::JointId grip_joint_ = -1;
  double grip_width_ = 0.0;
  RigidTransform X_HP_at_grip_;
  physics::GripLimits grip_limits_;
  Eigen::Vector3d grip_center_H_ = Eigen::Vector3d::Zero();
  int clamped_part_ = -1;
  RigidTransform X_VP_clamped_;

  // The fingers' (jaws') width when both first touched the part they are closing on (< 0: not
  // touching both), and the width the part then spanned between them: that plus what they had
  // pressed into it. Closing on, they only narrow it.
  struct Seat {
    double start = -1.0;
    double span = 0.0;
  };
  Seat g_seat_;
  Seat vg_seat_;
  std::vector<ObservedContact> last_contacts_;
  // The hand's (and held part's) contacts in the last steps of the previous motion, with the
  // time each was last seen: what a motion stopped by force at once was stopped by.
  struct RecentContact {
    double last_time = 0.0;
    double max_force = 0.0;
    AxisValues axes{};
    AxisValues readings{};
  };
  std::map<std::pair<physics::SurfaceId, physics::SurfaceId>, RecentContact> recent_contacts_;
  std::vector<RigidTransform> initial_poses_;  // true initial pose of every part
};

// The factory the runtime calls. Throws InputError for faults naming unknown parts.
std::unique_ptr<SimulatedLittleRobot> MakeSimulatedLittleRobot(const Scenario& scenario,
                                                               const SimulationOptions& options);

}  // namespace lama
