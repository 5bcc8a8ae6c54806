#pragma once
// A kinematic stand-in for the Little Robot, for fast and exactly predictable tests of the LLAMA
// runtime (issue #4). It implements robots/robot.h like the Bullet simulator (issue #3) but
// without dynamics: the hand moves along straight lines in axis space at each axis's speed, and
// contacts are boxes in the space of the hand's (x, y, z, rz) - configuration-space obstacles -
// that push back like springs:
//
//   - inside a box, the hand exerts stiffness * depth on the world along the face of least force
//     (the face it came through), so a guarded move into a face at position w stops by FORCE at
//     w + threshold / stiffness, to the axis resolution;
//   - the drives cannot push harder than `stall_force_n` (`stall_torque_nm` for rz): a motion that
//     would, stalls there and ends by TIME after the robot's time limit (V.3.2's fail-safe);
//   - a force servo (V.1.3's dependent motion) moves its axis, at most at the axis's speed, to
//     where the force on its channel equals the target; servos act while the goal axes move.
//
// Readings are quantized to each axis's resolution and hide a seeded positioning error drawn
// once per robot within each axis's accuracy (docs/robots.md), as the simulator's do; forces are
// exact (no sensor noise). Built from a scenario, the boxes come from the scene: for every fixed
// solid (table, vise jaws and pedestal, fixtures, parts on the table or in the vise) and every
// solid that moves with the hand (fingers, wrist, parts in the hand), the box of hand positions at
// which their axis-aligned bounding boxes overlap. Holes are not modelled (a part with a hole is
// its solid bounding box): the kinematic robot cannot make a fit; that is the simulator's job.
// The boxes are rebuilt at the start of every motion from the true g, vg, vry and rz.

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/model/robot_model.h"
#include "engine/model/scenario.h"
#include "robots/robot.h"

namespace lama {

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// A box in the space of the hand's x, y, z (in) and rz (rad). Unbounded dimensions have infinite
// limits.
struct KinematicObstacle {
  std::string a;  // what touches, ObservedContact::a ("PISTON-ROD/PIN-END-CYL")
  std::string b;  // what is touched ("PISTON-PIN/PIN")
  // Feature names for a contact through each face: [2 * dim + 0] when the hand moved towards
  // +dim (entering through the min face), [2 * dim + 1] towards -dim; empty: no feature.
  std::array<std::string, 6> a_feature;
  std::array<std::string, 6> b_feature;
  std::array<double, 4> min{-kUnbounded, -kUnbounded, -kUnbounded, -kUnbounded};
  std::array<double, 4> max{kUnbounded, kUnbounded, kUnbounded, kUnbounded};
  double stiffness = 400.0;           // N/in for x, y, z
  double torsional_stiffness = 20.0;  // N m/rad for rz
};

struct KinematicOptions {
  std::uint64_t seed = 1;
  bool positioning_error = true;      // draw the hidden error within each axis's accuracy
  double stiffness_n_per_in = 400.0;  // of the boxes derived from a scene
  double torsional_stiffness_nm_per_rad = 20.0;
  double stall_force_n = 30.0;   // the x, y, z drives push no harder
  double stall_torque_nm = 1.0;  // the rz drive
  double step_in = 1e-4;         // sampling step while something may touch (in)
  double step_rad = 1e-4;        // (rad)
};

class KinematicRobot : public Robot, public GroundTruth {
 public:
  // Rebuilds the obstacles from the true axis values (called at the start of every motion).
  using ObstacleSource = std::function<std::vector<KinematicObstacle>(const AxisValues&)>;
  // True part poses in T from the true axis values.
  using PoseSource = std::function<std::vector<RigidTransform>(const AxisValues&)>;

  // `start` holds the true axis values at the start.
  KinematicRobot(RobotModel model, const AxisValues& start,
                 std::vector<KinematicObstacle> obstacles, const KinematicOptions& options);

  void SetObstacleSource(ObstacleSource source);
  // An obstacle kept in addition to the source's (tests add walls and rotary stops this way).
  void AddObstacle(KinematicObstacle obstacle);
  void SetPoseSource(PoseSource source) { poses_ = std::move(source); }

  const RobotModel& model() const override { return model_; }
  MotionResult Move(const MotionRequest& request) override;
  AxisValues ReadAxes() const override;
  ForceReading ReadForces() override;
  double TimeSeconds() const override { return time_s_; }
  const GroundTruth* ground_truth() const override { return this; }

  std::vector<RigidTransform> PartPoses() const override;
  std::vector<ObservedContact> LastMotionContacts() const override { return contacts_; }

  const AxisValues& true_axes() const { return q_; }
  const AxisValues& hidden_error() const { return error_; }
  const std::vector<KinematicObstacle>& obstacles() const { return obstacles_; }
  // The exact force the hand exerts at true axis values `q`.
  ForceReading ForceAt(const AxisValues& q) const;

 private:
  struct Touch {
    int dim = -1;  // 0..3: the face's dimension
    int sign = 0;  // +1: the hand pushes towards +dim
    double force = 0.0;
  };
  Touch TouchOf(const KinematicObstacle& o, const AxisValues& q) const;
  void NoteContacts(const AxisValues& q, double time_s);
  bool Stalled(const ForceReading& f) const;
  double Quantize(Axis a, double v) const;
  // The axes `q` (true, with the hidden error) as the controller reads them.
  AxisValues ReadingsOf(const AxisValues& q) const;
  void RefreshObstacles();

  RobotModel model_;
  KinematicOptions options_;
  AxisValues q_{};                                  // true axis values
  AxisValues error_{};                              // reading = quantize(true - error)
  std::vector<KinematicObstacle> base_obstacles_;   // given at construction
  std::vector<KinematicObstacle> extra_obstacles_;  // AddObstacle
  std::vector<KinematicObstacle> obstacles_;        // in force for the current motion
  ObstacleSource source_;
  // The source's boxes depend only on rz, g, vg and vry: rebuilt when one of them changed.
  std::optional<std::array<double, 4>> source_key_;
  PoseSource poses_;
  double time_s_ = 0.0;
  std::vector<ObservedContact> contacts_;
  std::vector<int> contact_of_obstacle_;  // index into contacts_, -1 when none
};

// The robot of `scenario` as a kinematic robot: the hand starts where the scene puts it (else at
// the robot's home), the vise at the scene's angle and opening, with obstacles and part poses from
// the scene as described above.
std::unique_ptr<KinematicRobot> MakeKinematicRobot(const Scenario& scenario,
                                                   const KinematicOptions& options);

}  // namespace lama
