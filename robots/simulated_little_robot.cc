#include "robots/simulated_little_robot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <utility>

#include "engine/common/error.h"
#include "engine/common/text.h"
#include "engine/common/units.h"
#include "robots/axis_profile.h"
#include "robots/random_streams.h"
#include "robots/sensor_noise.h"

namespace lama {
namespace {

using physics::BodyId;
using physics::BodyKind;
using physics::Contact;
using physics::SurfaceId;

constexpr int kWristBox = 0;
constexpr int kFingerPlusBox = 1;
constexpr int kFingerMinusBox = 2;
constexpr int kJawPlusBox = 0;
constexpr int kJawMinusBox = 1;

std::size_t Idx(Axis a) { return static_cast<std::size_t>(a); }

bool IsCarriageAxis(Axis a) {
  return a == Axis::kX || a == Axis::kY || a == Axis::kZ || a == Axis::kRZ;
}

std::optional<ForceChannel> ChannelOf(Axis a) {
  switch (a) {
    case Axis::kX:
      return ForceChannel::kX;
    case Axis::kY:
      return ForceChannel::kY;
    case Axis::kZ:
      return ForceChannel::kZ;
    case Axis::kRZ:
      return ForceChannel::kR;
    default:
      return std::nullopt;
  }
}

double Yaw(const RigidTransform& X) { return std::atan2(X.rotation()(1, 0), X.rotation()(0, 0)); }

RigidTransform HandFrame(double x, double y, double z, double rz) {
  return RigidTransform(RotationZ(rz), Eigen::Vector3d(x, y, z));
}

// Bounding box of a part's solids in frame F, given X_FP.
}  // namespace

// A motion in progress.
struct SimulatedLittleRobot::Motion {
  struct Goal {
    Axis axis = Axis::kX;
    AxisProfile profile;
  };
  std::vector<Goal> goals;
  std::vector<ForceServo> servos;
  double elapsed = 0.0;
  bool gripped = false;  // the fingers closed on a part during this motion
  bool clamped = false;  // the vise closed on a part during this motion
  struct Seen {
    double max_force = 0.0;
    AxisValues axes{};
    AxisValues readings{};
    double first_time = 0.0;
  };
  std::map<std::pair<SurfaceId, SurfaceId>, Seen> contacts;
  std::set<std::pair<SurfaceId, SurfaceId>> resting;  // touching when the motion began
  // The hand's (and the held part's) contacts when the motion began: a motion stopped by force
  // before it made a contact of its own was stopped by these.
  std::map<std::pair<SurfaceId, SurfaceId>, Seen> at_start;
  bool first_in_world = false;  // no step had been taken: the first step shows the scene at rest
};

SimulatedLittleRobot::SimulatedLittleRobot(const Scenario& scenario,
                                           const SimulationOptions& options)
    : scene_(scenario.scene), robot_(scenario.robot), options_(options) {
  if (!options_.noise) {
    options_.positioning_error = false;
    options_.placement_uncertainty = false;
    options_.sensor_noise = false;
  }
  LAMA_CHECK(options_.world.time_step_s > 0 && options_.hand_mass_kg > 0);
  world_ = std::make_unique<physics::PhysicsWorld>(scene_, options_.world, options_.friction_scale);
  noise_ = std::make_unique<SensorNoise>(robot_.sensor, options_.seed, options_.sensor_noise);

  RandomStream axis_errors(options_.seed, "axis-error");
  for (int i = 0; i < kAxisCount; ++i) {
    const AxisSpec& s = robot_.axes[static_cast<std::size_t>(i)];
    const double e = axis_errors.Uniform(-s.accuracy, s.accuracy);  // drawn for every axis
    errors_[static_cast<std::size_t>(i)] = s.present && options_.positioning_error ? e : 0.0;
  }

  // The wrist: a critically damped spring whose frequency with the hand's mass is a fixed fraction
  // of the step rate.
  const double omega = options_.wrist_omega_dt / options_.world.time_step_s;
  const double m = options_.hand_mass_kg;
  k_lin_ = m * omega * omega * kMetersPerInch;  // N/m -> N/in
  c_lin_ = 2.0 * m * omega * kMetersPerInch;
  const double I = options_.hand_inertia_z_kg_in2 * kMetersPerInch * kMetersPerInch;
  k_rot_ = I * omega * omega;
  c_rot_ = 2.0 * I * omega;

  BuildWorld();
  true_forces_ = WristForce();
  reading_ = noise_->Sample(true_forces_);
}

SimulatedLittleRobot::~SimulatedLittleRobot() = default;

std::unique_ptr<SimulatedLittleRobot> MakeSimulatedLittleRobot(const Scenario& scenario,
                                                               const SimulationOptions& options) {
  return std::make_unique<SimulatedLittleRobot>(scenario, options);
}

void SimulatedLittleRobot::BuildWorld() {
  // Initial axes: the scene's hand and vise, else the robot's homes.
  for (int i = 0; i < kAxisCount; ++i)
    cmd_[static_cast<std::size_t>(i)] = robot_.axes[static_cast<std::size_t>(i)].home;
  if (scene_.hand.given) {
    cmd_[Idx(Axis::kX)] = scene_.hand.position_T.x();
    cmd_[Idx(Axis::kY)] = scene_.hand.position_T.y();
    cmd_[Idx(Axis::kZ)] = scene_.hand.position_T.z();
    cmd_[Idx(Axis::kRZ)] = scene_.hand.angle;
    cmd_[Idx(Axis::kG)] = scene_.hand.opening;
  }
  if (scene_.vise) {
    cmd_[Idx(Axis::kVRY)] = scene_.vise->angle;
    cmd_[Idx(Axis::kVG)] = scene_.vise->opening;
  }
  // The arm is where it was told to be, off by its hidden error; the fingers' and jaws' openings
  // are what the scene says they are (parts sit in them).
  for (Axis a : {Axis::kX, Axis::kY, Axis::kZ, Axis::kRZ})
    carriage_true_[Idx(a)] = cmd_[Idx(a)] + errors_[Idx(a)];
  carriage_prev_ = carriage_true_;
  g_true_ = cmd_[Idx(Axis::kG)];
  cmd_[Idx(Axis::kG)] = g_true_ - errors_[Idx(Axis::kG)];
  vry_true_ = cmd_[Idx(Axis::kVRY)] + errors_[Idx(Axis::kVRY)];
  vg_true_ = cmd_[Idx(Axis::kVG)];
  cmd_[Idx(Axis::kVG)] = vg_true_ - errors_[Idx(Axis::kVG)];

  // Table, vise, fixtures.
  {
    physics::BoxBodySpec table;
    table.name = "TABLE";
    table.kind = BodyKind::kStatic;
    table.boxes.push_back(
        {"TABLE", scene_.table.size, scene_.table.X_T_box(), scene_.table.material});
    static_bodies_.push_back(world_->AddBoxes(table));
  }
  if (scene_.vise) {
    const Vise& v = *scene_.vise;
    physics::BoxBodySpec pedestal;
    pedestal.name = "VISE";
    pedestal.kind = BodyKind::kStatic;
    pedestal.boxes.push_back(
        {"PEDESTAL", v.pedestal_size, RigidTransform(v.pedestal_center_T), v.material});
    static_bodies_.push_back(world_->AddBoxes(pedestal));
    physics::BoxBodySpec jaws;
    jaws.name = "VISE";
    jaws.kind = BodyKind::kKinematic;
    jaws.X_TR = v.X_TV(vry_true_);
    jaws.boxes.push_back({"JAW+", v.jaw_size, v.X_V_jaw(+1, vg_true_), v.material});
    jaws.boxes.push_back({"JAW-", v.jaw_size, v.X_V_jaw(-1, vg_true_), v.material});
    vise_ = world_->AddBoxes(jaws);
  }
  for (const Fixture& f : scene_.fixtures) {
    physics::BoxBodySpec spec;
    spec.name = "FIXTURE";
    spec.kind = BodyKind::kStatic;
    spec.boxes.push_back({f.name, f.size, f.X_TF, f.material});
    static_bodies_.push_back(world_->AddBoxes(spec));
  }

  // The hand: wrist and fingers (Fig 4.7), its centre of mass at the wrist's centre.
  const HandModel& hm = robot_.hand;
  physics::BoxBodySpec hand;
  hand.name = "HAND";
  hand.kind = BodyKind::kDynamic;
  hand.X_TR = CarriagePose();
  hand.boxes.push_back({"WRIST", hm.wrist_size, hm.X_H_wrist(), hm.material});
  hand.boxes.push_back({"FINGER+", hm.finger_size, hm.X_H_finger(+1, g_true_), hm.material});
  hand.boxes.push_back({"FINGER-", hm.finger_size, hm.X_H_finger(-1, g_true_), hm.material});
  hand.mass_kg = options_.hand_mass_kg;
  hand.com_R = hm.X_H_wrist().translation();
  hand.inertia_kg_in2 = Eigen::Vector3d::Constant(options_.hand_inertia_z_kg_in2);
  hand_ = world_->AddBoxes(hand);
  world_->SetGravityEnabled(hand_, false);  // the carriage carries it: a tared sensor
  world_->SetRotationAxes(hand_, false, false, true);

  // Parts at their true initial poses.
  for (const std::string& name : options_.missing_parts) {
    if (scene_.FindPart(ToUpper(name)) < 0)
      throw InputError(
          SourceLocation{"--inject", 0, 0},
          "missing:" + name + ": no such part (the scene has " + scene_.PartNames() + ")");
  }
  for (const PartOffsetFault& f : options_.part_offsets) {
    if (scene_.FindPart(ToUpper(f.part)) < 0)
      throw InputError(
          SourceLocation{"--inject", 0, 0},
          "offset:" + f.part + ": no such part (the scene has " + scene_.PartNames() + ")");
  }
  part_bodies_.assign(scene_.parts.size(), -1);
  initial_poses_.assign(scene_.parts.size(), RigidTransform());
  const RigidTransform X_TH = CarriagePose();
  const RigidTransform X_TV = scene_.vise ? scene_.vise->X_TV(vry_true_) : RigidTransform();
  for (std::size_t i = 0; i < scene_.parts.size(); ++i) {
    const int index = static_cast<int>(i);
    const Part& part = scene_.parts[i];
    const Placement* pl = scene_.PlacementOf(index);
    if (pl == nullptr) continue;
    RigidTransform X_TF;
    std::optional<Eigen::Vector3d> closing_T;  // a held part is fixed along the closing direction
    switch (pl->frame) {
      case PlacementFrame::kTable:
        break;
      case PlacementFrame::kVise:
        X_TF = X_TV;
        closing_T = X_TV.rotation().col(1);
        break;
      case PlacementFrame::kHand:
        X_TF = X_TH;
        closing_T = X_TH.rotation().col(0);
        break;
    }
    RigidTransform X_TP = X_TF * pl->X_FP;
    if (options_.placement_uncertainty) {
      // V.2.1's ranges: within `position` in T's xy plane, `z` along T's z, `angle` about T's z.
      // Jaws fix a clamped part along their closing direction and in every rotation but the one
      // about it, so there the angle turns about the closing direction instead.
      RandomStream s(options_.seed, "placement/" + part.name);
      const PlacementUncertainty& u = pl->uncertainty;
      const double rho = u.position_radius * std::sqrt(s.Uniform01());
      const double phi = s.Uniform(0.0, 2 * kPi);
      Eigen::Vector3d d(rho * std::cos(phi), rho * std::sin(phi), s.Uniform(-u.z, u.z));
      const double angle = s.Uniform(-u.angle, u.angle);
      Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
      if (closing_T) {
        d -= d.dot(*closing_T) * *closing_T;
        axis = *closing_T;
      }
      X_TP = RigidTransform(RotationAbout(axis, angle) * X_TP.rotation(), X_TP.translation() + d);
    }
    for (const PartOffsetFault& f : options_.part_offsets) {
      if (scene_.FindPart(ToUpper(f.part)) != index) continue;
      X_TP =
          RigidTransform(RotationZ(f.angle_z) * X_TP.rotation(), X_TP.translation() + f.offset_T);
    }
    initial_poses_[i] = X_TP;
    bool missing = false;
    for (const std::string& name : options_.missing_parts) {
      if (scene_.FindPart(ToUpper(name)) == index) missing = true;
    }
    if (missing) continue;
    part_bodies_[i] = world_->AddPart(index, X_TP);
  }
  CheckOffsetPartsAreClear();

  // Parts placed in the fingers or the jaws are held when both touch them.
  auto touches_both = [&](BodyId holder, BodyId held, int box_a, int box_b) {
    bool a = false;
    bool b = false;
    for (const Contact& c : world_->ContactsBetween(holder, held)) {
      const SurfaceId& s = c.a.body == holder ? c.a : c.b;
      if (c.distance_in > 2 * options_.world.margin_in) continue;
      if (s.component == box_a) a = true;
      if (s.component == box_b) b = true;
    }
    return a && b;
  };
  for (std::size_t i = 0; i < scene_.parts.size(); ++i) {
    const Placement* pl = scene_.PlacementOf(static_cast<int>(i));
    const BodyId body = part_bodies_[i];
    if (pl == nullptr || body < 0) continue;
    if (pl->frame == PlacementFrame::kHand && held_part_ < 0 &&
        touches_both(hand_, body, kFingerPlusBox, kFingerMinusBox)) {
      GripPart(static_cast<int>(i), g_true_);
    }
    if (pl->frame == PlacementFrame::kVise && vise_ >= 0 && clamped_part_ < 0 &&
        touches_both(vise_, body, kJawPlusBox, kJawMinusBox)) {
      ClampPart(static_cast<int>(i));
    }
  }
}

// An offset fault moves a part's true start; one that sinks it into the table, the vise, the hand
// or another part is no world at all (the physics would throw the part out at the first step),
// so it is refused as bad input, naming what it overlaps and how deep.
void SimulatedLittleRobot::CheckOffsetPartsAreClear() const {
  constexpr double kDeepest = 1e-3;  // in: well beyond resting contact, well inside any fault
  for (const PartOffsetFault& f : options_.part_offsets) {
    const int index = scene_.FindPart(ToUpper(f.part));
    const physics::BodyId body = part_bodies_[static_cast<std::size_t>(index)];
    if (body < 0) continue;  // also missing
    const std::string off = scene_.table.WhereOff(
        scene_.part(index).name, initial_poses_[static_cast<std::size_t>(index)].translation());
    if (!off.empty()) {
      throw InputError(SourceLocation{f.option, 0, 0},
                       "offset:" + f.part + ": with the offset " + off);
    }
    for (physics::BodyId other = 0; other < world_->body_count(); ++other) {
      if (other == body) continue;
      double depth = 0.0;
      for (const Contact& c : world_->ContactsBetween(body, other)) {
        depth = std::max(depth, -c.distance_in);
      }
      if (depth > kDeepest) {
        throw InputError(
            SourceLocation{f.option, 0, 0},
            fmt::format("offset:{}: the offset puts {} {:.4g} in into {}: an offset "
                        "fault must leave the part clear of everything",
                        f.part, scene_.part(index).name, depth, world_->body_name(other)));
      }
    }
  }
}

RigidTransform SimulatedLittleRobot::CarriagePose() const {
  return HandFrame(carriage_true_[Idx(Axis::kX)], carriage_true_[Idx(Axis::kY)],
                   carriage_true_[Idx(Axis::kZ)], carriage_true_[Idx(Axis::kRZ)]);
}

RigidTransform SimulatedLittleRobot::HandPose() const { return world_->Pose(hand_); }

double SimulatedLittleRobot::TimeSeconds() const { return world_->time_s(); }
long SimulatedLittleRobot::steps() const { return world_->step_count(); }

AxisValues SimulatedLittleRobot::TrueAxes() const {
  AxisValues v{};
  const RigidTransform X_TH = HandPose();
  v[Idx(Axis::kX)] = X_TH.translation().x();
  v[Idx(Axis::kY)] = X_TH.translation().y();
  v[Idx(Axis::kZ)] = X_TH.translation().z();
  v[Idx(Axis::kRZ)] = Yaw(X_TH);
  v[Idx(Axis::kG)] = g_true_;
  v[Idx(Axis::kVRY)] = vry_true_;
  v[Idx(Axis::kVG)] = vg_true_;
  return v;
}

double SimulatedLittleRobot::Reading(Axis axis) const {
  return TrueAxes()[Idx(axis)] - errors_[Idx(axis)];
}

AxisValues SimulatedLittleRobot::ReadAxes() const {
  const AxisValues t = TrueAxes();
  AxisValues v{};
  for (int i = 0; i < kAxisCount; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const AxisSpec& s = robot_.axes[k];
    if (s.present) v[k] = Quantize(t[k] - errors_[k], s.resolution);
  }
  return v;
}

ForceReading SimulatedLittleRobot::sensor_bias() const { return noise_->bias(); }

bool SimulatedLittleRobot::PartPresent(int part) const {
  return part >= 0 && part < static_cast<int>(part_bodies_.size()) &&
         part_bodies_[static_cast<std::size_t>(part)] >= 0;
}

std::vector<RigidTransform> SimulatedLittleRobot::PartPoses() const {
  std::vector<RigidTransform> poses = initial_poses_;
  for (std::size_t i = 0; i < part_bodies_.size(); ++i) {
    if (part_bodies_[i] >= 0) poses[i] = world_->Pose(part_bodies_[i]);
  }
  return poses;
}

std::vector<ObservedContact> SimulatedLittleRobot::LastMotionContacts() const {
  return last_contacts_;
}

GripStatus SimulatedLittleRobot::Grip() const {
  GripStatus g;
  if (held_part_ < 0) return g;
  g.part = held_part_;
  g.width_in = grip_width_;
  const physics::GripState s = world_->Grip(grip_joint_);
  g.slip_in = s.slip_in;
  g.slip_rad = s.slip_rad;
  g.X_HP = HandPose().inverse() * world_->Pose(part_bodies_[static_cast<std::size_t>(held_part_)]);
  g.X_HP_at_grip = X_HP_at_grip_;
  g.force_limit_n = grip_limits_.force_n;
  g.torque_limit_nm = grip_limits_.torque_nm;
  g.center_H = grip_center_H_;
  return g;
}

void SimulatedLittleRobot::GripPart(int part, double width) {
  const BodyId body = part_bodies_[static_cast<std::size_t>(part)];
  held_part_ = part;
  grip_width_ = width;
  g_true_ = width;
  cmd_[Idx(Axis::kG)] = width - errors_[Idx(Axis::kG)];
  world_->SetBoxCollisionEnabled(hand_, kFingerPlusBox, body, false);
  world_->SetBoxCollisionEnabled(hand_, kFingerMinusBox, body, false);
  const double mass = world_->mass_kg(body);
  if (options_.scale_held_inertia && mass < options_.hand_mass_kg)
    world_->SetInertiaScale(body, options_.hand_mass_kg / mass);
  world_->SetSleepAllowed(body, false);
  // The grip frame: between the fingers, at the centre of the patch where the part meets the
  // fingers' faces; x is the closing direction.
  const HandModel& hm = robot_.hand;
  const RigidTransform X_TH = HandPose();
  const RigidTransform X_TP = world_->Pose(body);
  X_HP_at_grip_ = X_TH.inverse() * X_TP;
  const FingerPatch patch = FingerPatchOf(hm, scene_.part(part), X_HP_at_grip_);
  const Eigen::Vector3d center_H = patch.center_H();
  // Each finger presses with the grip force; friction gives mu times that per finger along the
  // faces, and about the closing direction the patch's turning torque.
  const Part& p = scene_.part(part);
  const double mu = options_.friction_scale * scene_.Friction(hm.material, p.material);
  const double normal = hm.grip_force_n * options_.grip_scale;
  physics::GripLimits limits;
  limits.force_n = 2.0 * mu * normal;
  limits.torque_nm = patch.TurningTorque(mu, normal) * kMetersPerInch;
  grip_limits_ = limits;
  grip_center_H_ = center_H;
  grip_joint_ = world_->AddGrip(hand_, body, X_TH * RigidTransform(center_H), limits);
}

void SimulatedLittleRobot::ReleaseGrip() {
  if (held_part_ < 0) return;
  const BodyId body = part_bodies_[static_cast<std::size_t>(held_part_)];
  world_->RemoveJoint(grip_joint_);
  world_->SetBoxCollisionEnabled(hand_, kFingerPlusBox, body, true);
  world_->SetBoxCollisionEnabled(hand_, kFingerMinusBox, body, true);
  world_->SetInertiaScale(body, 1.0);
  world_->SetSleepAllowed(body, true);
  held_part_ = -1;
  grip_joint_ = -1;
}

void SimulatedLittleRobot::ClampPart(int part) {
  const BodyId body = part_bodies_[static_cast<std::size_t>(part)];
  clamped_part_ = part;
  // Clamped with the vise's grip, the part cannot slip under anything the arm can push (the arm's
  // thrust is limited to the sensor's range, far below the vise's grip times friction): it moves
  // with the jaws, as a kinematic body.
  world_->SetKind(body, BodyKind::kKinematic);
  world_->SetCollisionEnabled(vise_, body, false);
  X_VP_clamped_ = scene_.vise->X_TV(vry_true_).inverse() * world_->Pose(body);
  vg_true_ = std::max(vg_true_, 0.0);
  cmd_[Idx(Axis::kVG)] = vg_true_ - errors_[Idx(Axis::kVG)];
}

void SimulatedLittleRobot::ReleaseClamp() {
  if (clamped_part_ < 0) return;
  const BodyId body = part_bodies_[static_cast<std::size_t>(clamped_part_)];
  world_->SetKind(body, BodyKind::kDynamic);
  world_->SetCollisionEnabled(vise_, body, true);
  clamped_part_ = -1;
}

ForceReading SimulatedLittleRobot::WristForce() const {
  const double dt = options_.world.time_step_s;
  const RigidTransform X_TH = HandPose();
  const Eigen::Vector3d v_h = world_->Velocity(hand_);
  const double w_h = world_->AngularVelocity(hand_).z();
  ForceReading f;
  double* out[3] = {&f.x, &f.y, &f.z};
  for (int i = 0; i < 3; ++i) {
    const std::size_t a = static_cast<std::size_t>(i);
    const double v_c = (carriage_true_[a] - carriage_prev_[a]) / dt;
    *out[i] = k_lin_ * (carriage_true_[a] - X_TH.translation()[i]) + c_lin_ * (v_c - v_h[i]);
  }
  const std::size_t rz = Idx(Axis::kRZ);
  const double w_c = (carriage_true_[rz] - carriage_prev_[rz]) / dt;
  f.r = k_rot_ * WrapAngle(carriage_true_[rz] - Yaw(X_TH)) + c_rot_ * (w_c - w_h);
  return f;
}

void SimulatedLittleRobot::ApplyWristSpring() {
  const ForceReading f = WristForce();
  world_->ApplyForce(hand_, Eigen::Vector3d(f.x, f.y, f.z));
  world_->ApplyTorque(hand_, Eigen::Vector3d(0, 0, f.r));
}

void SimulatedLittleRobot::UpdateCarriage(Motion* motion) {
  const double dt = options_.world.time_step_s;
  if (motion != nullptr) {
    for (const Motion::Goal& g : motion->goals) {
      if (IsCarriageAxis(g.axis)) cmd_[Idx(g.axis)] = g.profile.Position(motion->elapsed + dt);
    }
    // Dependent motions: admittance, the carriage moving so that the read force approaches the
    // desired one.
    for (const ForceServo& s : motion->servos) {
      const AxisSpec& spec = robot_.axis(s.axis);
      const bool rot = s.axis == Axis::kRZ;
      const double gain = 1.0 / ((rot ? k_rot_ : k_lin_) * options_.servo_time_constant_s);
      const double v = std::clamp(gain * (s.force - reading_.Get(*ChannelOf(s.axis))),
                                  -spec.max_speed, spec.max_speed);
      cmd_[Idx(s.axis)] = std::clamp(cmd_[Idx(s.axis)] + v * dt, spec.min, spec.max);
    }
  }
  // The servo's thrust is limited to the sensor's range: the carriage does not run further than
  // that from a blocked hand (the axis stalls).
  const RigidTransform X_TH = HandPose();
  const double f_max = robot_.sensor.force_range_n > 0 ? robot_.sensor.force_range_n : 1e9;
  const double t_max = robot_.sensor.torque_range_nm > 0 ? robot_.sensor.torque_range_nm : 1e9;
  carriage_prev_ = carriage_true_;
  const Axis lin[3] = {Axis::kX, Axis::kY, Axis::kZ};
  for (int i = 0; i < 3; ++i) {
    const std::size_t a = Idx(lin[i]);
    const double want = cmd_[a] + errors_[a];
    const double reach = f_max / k_lin_;
    const double h = X_TH.translation()[i];
    carriage_true_[a] = std::clamp(want, h - reach, h + reach);
  }
  const std::size_t rz = Idx(Axis::kRZ);
  const double yaw = Yaw(X_TH);
  const double want = cmd_[rz] + errors_[rz];
  const double reach = t_max / k_rot_;
  carriage_true_[rz] = yaw + std::clamp(WrapAngle(want - yaw), -reach, reach);
}

void SimulatedLittleRobot::UpdateGrip(Motion* motion) {
  const double dt = options_.world.time_step_s;
  double target = g_true_;
  bool moving = false;
  if (motion != nullptr) {
    for (const Motion::Goal& g : motion->goals) {
      if (g.axis != Axis::kG) continue;
      moving = true;
      cmd_[Idx(Axis::kG)] = g.profile.Position(motion->elapsed + dt);
      target = cmd_[Idx(Axis::kG)] + errors_[Idx(Axis::kG)];
    }
  }
  if (!moving) return;
  if (held_part_ >= 0) {
    if (target <= grip_width_ + 1e-9) {
      // Closed on the part: the fingers stay.
      cmd_[Idx(Axis::kG)] = grip_width_ - errors_[Idx(Axis::kG)];
      return;
    }
    ReleaseGrip();
  }
  target = std::clamp(target, 0.0, robot_.hand.max_opening);
  if (target == g_true_) return;
  g_true_ = target;
  world_->SetBoxPose(hand_, kFingerPlusBox, robot_.hand.X_H_finger(+1, g_true_));
  world_->SetBoxPose(hand_, kFingerMinusBox, robot_.hand.X_H_finger(-1, g_true_));
}

void SimulatedLittleRobot::UpdateVise(Motion* motion) {
  if (vise_ < 0) return;
  const double dt = options_.world.time_step_s;
  double vg = vg_true_;
  double vry = vry_true_;
  bool vg_moving = false;
  if (motion != nullptr) {
    for (const Motion::Goal& g : motion->goals) {
      if (g.axis == Axis::kVRY) {
        cmd_[Idx(Axis::kVRY)] = g.profile.Position(motion->elapsed + dt);
        vry = cmd_[Idx(Axis::kVRY)] + errors_[Idx(Axis::kVRY)];
      }
      if (g.axis == Axis::kVG) {
        vg_moving = true;
        cmd_[Idx(Axis::kVG)] = g.profile.Position(motion->elapsed + dt);
        vg = cmd_[Idx(Axis::kVG)] + errors_[Idx(Axis::kVG)];
      }
    }
  }
  if (vg_moving && clamped_part_ >= 0) {
    if (vg <= vg_true_ + 1e-9) {
      vg = vg_true_;  // closed on the part
      cmd_[Idx(Axis::kVG)] = vg_true_ - errors_[Idx(Axis::kVG)];
    } else {
      ReleaseClamp();
    }
  }
  vg = std::max(vg, 0.0);
  const Vise& v = *scene_.vise;
  if (vry != vry_true_) {
    vry_true_ = vry;
    world_->SetPose(vise_, v.X_TV(vry_true_));
  }
  if (vg != vg_true_) {
    vg_true_ = vg;
    world_->SetBoxPose(vise_, kJawPlusBox, v.X_V_jaw(+1, vg_true_));
    world_->SetBoxPose(vise_, kJawMinusBox, v.X_V_jaw(-1, vg_true_));
  }
  if (clamped_part_ >= 0) {
    world_->SetPose(part_bodies_[static_cast<std::size_t>(clamped_part_)],
                    v.X_TV(vry_true_) * X_VP_clamped_);
  }
}

void SimulatedLittleRobot::Step(Motion* motion) {
  const bool closing_g = [&] {
    if (motion == nullptr) return false;
    for (const Motion::Goal& g : motion->goals) {
      if (g.axis == Axis::kG && g.profile.target() + errors_[Idx(Axis::kG)] < g_true_) return true;
    }
    return false;
  }();
  const bool closing_vg = [&] {
    if (motion == nullptr) return false;
    for (const Motion::Goal& g : motion->goals) {
      if (g.axis == Axis::kVG && g.profile.target() + errors_[Idx(Axis::kVG)] < vg_true_)
        return true;
    }
    return false;
  }();
  UpdateCarriage(motion);
  UpdateGrip(motion);
  UpdateVise(motion);
  ApplyWristSpring();
  world_->Step();
  true_forces_ = WristForce();
  reading_ = noise_->Sample(true_forces_);

  // Fingers (or jaws) closing stop when both press on the same part. A part that touches both
  // only at points (a pin yawed between flat pads) is pushed by them as they close on: the grip
  // is taken once both sides press into it (it no longer gives way), or after kSeatTravelIn more
  // closing (docs/physics.md, Grasping).
  constexpr double kSeatDepthIn = 2e-4;
  constexpr double kSeatTravelIn = 0.005;
  struct Touch {
    int part = -1;
    bool seated = false;
    double depth = 0.0;  // in: how far the two sides have pressed into it, together
  };
  auto closed_on = [&](BodyId holder, int box_a, int box_b) {
    std::map<BodyId, std::pair<double, double>> deepest;  // per body: box a's, box b's distance
    for (const Contact& c : world_->contacts()) {
      const bool a_is = c.a.body == holder;
      if (!a_is && c.b.body != holder) continue;
      const SurfaceId& mine = a_is ? c.a : c.b;
      const SurfaceId& other = a_is ? c.b : c.a;
      if (world_->part_of(other.body) < 0 || c.distance_in > 2 * options_.world.margin_in) continue;
      auto [it, inserted] = deepest.try_emplace(other.body, 1e9, 1e9);
      if (mine.component == box_a) it->second.first = std::min(it->second.first, c.distance_in);
      if (mine.component == box_b) it->second.second = std::min(it->second.second, c.distance_in);
    }
    Touch t;
    for (const auto& [body, d] : deepest) {
      if (d.first > 1e8 || d.second > 1e8) continue;
      t.part = world_->part_of(body);
      t.seated = d.first < -kSeatDepthIn && d.second < -kSeatDepthIn;
      t.depth = std::max(0.0, -d.first) + std::max(0.0, -d.second);
      break;
    }
    return t;
  };
  // A close that ended before the part gave no more way starts afresh next time.
  if (!closing_g) g_seat_.start = -1;
  if (!closing_vg) vg_seat_.start = -1;
  // Whether to take hold now; if so, `width` becomes the part's: the gap plus what the two sides
  // pressed into it, but no more than it spanned when both first touched it (the deepest point of
  // a side can overstate how far it pressed: a pad's end edge on the pin, docs/physics.md).
  auto take_hold = [&](const Touch& t, Seat* seat, double* width) {
    if (t.part < 0) {
      seat->start = -1;
      return false;
    }
    if (seat->start < 0) {
      seat->start = *width;
      seat->span = *width + t.depth;
    }
    if (!t.seated && seat->start - *width < kSeatTravelIn) return false;
    *width = std::min(*width + t.depth, seat->span);
    seat->start = -1;
    return true;
  };
  if (closing_g && held_part_ < 0) {
    const Touch t = closed_on(hand_, kFingerPlusBox, kFingerMinusBox);
    if (take_hold(t, &g_seat_, &g_true_)) {
      world_->SetBoxPose(hand_, kFingerPlusBox, robot_.hand.X_H_finger(+1, g_true_));
      world_->SetBoxPose(hand_, kFingerMinusBox, robot_.hand.X_H_finger(-1, g_true_));
      GripPart(t.part, g_true_);
      if (motion != nullptr) motion->gripped = true;
    }
  }
  if (closing_vg && clamped_part_ < 0 && vise_ >= 0) {
    const Touch t = closed_on(vise_, kJawPlusBox, kJawMinusBox);
    if (take_hold(t, &vg_seat_, &vg_true_)) {
      const Vise& v = *scene_.vise;
      world_->SetBoxPose(vise_, kJawPlusBox, v.X_V_jaw(+1, vg_true_));
      world_->SetBoxPose(vise_, kJawMinusBox, v.X_V_jaw(-1, vg_true_));
      ClampPart(t.part);
      if (motion != nullptr) motion->clamped = true;
    }
  }
  if (motion != nullptr) {
    RecordContacts(motion);
    motion->elapsed += options_.world.time_step_s;
  }
  if (options_.snapshot_every_steps > 0 && options_.on_snapshot &&
      world_->step_count() % options_.snapshot_every_steps == 0) {
    options_.on_snapshot(Snapshot());
  }
}

void SimulatedLittleRobot::RecordContacts(Motion* motion) {
  const double dt = options_.world.time_step_s;
  const BodyId held = held_part_ >= 0 ? part_bodies_[static_cast<std::size_t>(held_part_)] : -1;
  // The axes (true and as read) when these contacts were seen: taken once, on the first one.
  std::optional<std::pair<AxisValues, AxisValues>> axes;
  auto axes_now = [&]() -> const std::pair<AxisValues, AxisValues>& {
    if (!axes) axes.emplace(TrueAxes(), ReadAxes());
    return *axes;
  };
  for (const Contact& c : world_->contacts()) {
    if (c.normal_impulse_ns <= 0) continue;
    // The hand's side (or what it holds) first, else the lower body.
    const bool a_first = c.a.body == hand_ || c.a.body == held ||
                         (c.b.body != hand_ && c.b.body != held && c.a.body < c.b.body);
    const auto key = a_first ? std::make_pair(c.a, c.b) : std::make_pair(c.b, c.a);
    const bool mine = key.first.body == hand_ || key.first.body == held;
    // Parts resting on what supports them (found on the world's first step, before which no
    // contacts are known) are not contacts of the motion.
    if (!mine && motion->first_in_world && world_->step_count() <= 1) motion->resting.insert(key);
    if (!mine && motion->resting.count(key) > 0) continue;  // untouched by this motion
    const double force = c.normal_impulse_ns / dt;
    if (mine) {
      RecentContact& r = recent_contacts_[key];
      r.last_time = world_->time_s();
      r.max_force = force;
      std::tie(r.axes, r.readings) = axes_now();
    }
    auto [it, inserted] = motion->contacts.try_emplace(key);
    if (inserted) {
      std::tie(it->second.axes, it->second.readings) = axes_now();
      it->second.first_time = world_->time_s();
    }
    it->second.max_force = std::max(it->second.max_force, force);
  }
}

void SimulatedLittleRobot::ValidateRequest(const MotionRequest& request) const {
  std::set<Axis> used;
  for (const AxisGoal& g : request.goals) {
    const AxisSpec& s = robot_.axis(g.axis);
    const std::string name(ToString(g.axis));
    if (!s.present) throw InputError(request.source, "the robot has no axis " + name);
    if (!used.insert(g.axis).second)
      throw InputError(request.source, "axis " + name + " is moved twice in one motion");
    const double tol = 1e-9 + s.resolution / 2;
    if (!std::isfinite(g.target) || g.target < s.min - tol || g.target > s.max + tol) {
      throw InputError(request.source, "target " + std::to_string(g.target) + " of axis " + name +
                                           " is outside its travel [" + std::to_string(s.min) +
                                           ", " + std::to_string(s.max) + "]");
    }
  }
  for (const ForceServo& sv : request.servos) {
    const std::string name(ToString(sv.axis));
    if (!robot_.axis(sv.axis).present)
      throw InputError(request.source, "the robot has no axis " + name);
    if (!ChannelOf(sv.axis))
      throw InputError(request.source, "axis " + name + " has no force channel to servo to");
    if (!used.insert(sv.axis).second)
      throw InputError(request.source, "axis " + name + " is both moved and force-servoed");
    if (!std::isfinite(sv.force))
      throw InputError(request.source, "force servo of axis " + name + " is not a number");
  }
}

MotionResult SimulatedLittleRobot::Move(const MotionRequest& request) {
  ValidateRequest(request);
  Motion motion;
  for (const AxisGoal& g : request.goals) {
    const AxisSpec& s = robot_.axis(g.axis);
    const double target = std::clamp(Quantize(g.target, s.resolution), s.min, s.max);
    motion.goals.push_back(
        {g.axis, AxisProfile(cmd_[Idx(g.axis)], target, s.max_speed, s.max_accel)});
  }
  motion.servos = request.servos;
  // Closing fingers (or jaws) already closed on a part stop at once: the grip force is there.
  for (const Motion::Goal& g : motion.goals) {
    if (g.axis == Axis::kG && held_part_ >= 0 &&
        g.profile.target() + errors_[Idx(Axis::kG)] <= grip_width_ + 1e-9)
      motion.gripped = true;
    if (g.axis == Axis::kVG && clamped_part_ >= 0 &&
        g.profile.target() + errors_[Idx(Axis::kVG)] <= vg_true_ + 1e-9)
      motion.clamped = true;
  }
  {
    const BodyId held = held_part_ >= 0 ? part_bodies_[static_cast<std::size_t>(held_part_)] : -1;
    // Parts riding with a carried part rest where their ride began (they do not touch it while
    // they ride).
    std::vector<Contact> touching = world_->contacts();
    const std::vector<Contact> riding = world_->riding_contacts();
    touching.insert(touching.end(), riding.begin(), riding.end());
    for (const Contact& c : touching) {
      if (c.normal_impulse_ns <= 0) continue;
      const bool a_first = c.a.body == hand_ || c.a.body == held ||
                           (c.b.body != hand_ && c.b.body != held && c.a.body < c.b.body);
      motion.resting.insert(a_first ? std::make_pair(c.a, c.b) : std::make_pair(c.b, c.a));
    }
    // A contact can spring back for a step or two while the wrist still reads it: the last 5 ms.
    for (const auto& [key, recent] : recent_contacts_) {
      if (recent.last_time < world_->time_s() - 0.005) continue;
      Motion::Seen& seen = motion.at_start[key];
      seen.axes = recent.axes;
      seen.readings = recent.readings;
      seen.first_time = recent.last_time;
      seen.max_force = recent.max_force;
    }
    recent_contacts_.clear();
    motion.first_in_world = world_->step_count() == 0;
  }

  MotionResult result;
  result.start = ReadAxes();
  result.start_time_s = TimeSeconds();
  const double dt = options_.world.time_step_s;
  // "No perceptible motion" (V.3.2): none of the motion's axes moved more than still_speed * limit
  // within the time limit (rotary axes: still_speed read as rad/s per inch).
  std::vector<Axis> moving;
  for (const Motion::Goal& g : motion.goals) moving.push_back(g.axis);
  for (const ForceServo& s : motion.servos) moving.push_back(s.axis);
  const double still = robot_.still_speed * robot_.time_limit_s;
  std::vector<double> anchor;
  for (Axis a : moving) anchor.push_back(Reading(a));
  double anchor_time = TimeSeconds();

  const bool any_goal = !motion.goals.empty();
  const bool anything = any_goal || !motion.servos.empty();
  while (true) {
    if (request.stop_when && request.stop_when->Evaluate(reading_, options_.equal_tolerance_n,
                                                         options_.equal_tolerance_nm)) {
      result.termination = Termination::kForce;
      break;
    }
    if (!anything) {
      result.termination = Termination::kPosition;
      break;
    }
    if (any_goal) {
      bool done = true;
      const AxisValues t = TrueAxes();
      for (const Motion::Goal& g : motion.goals) {
        const AxisSpec& s = robot_.axis(g.axis);
        if (g.axis == Axis::kG && motion.gripped) continue;
        if (g.axis == Axis::kVG && motion.clamped) continue;
        if (motion.elapsed < g.profile.duration()) {
          done = false;
          break;
        }
        if (IsCarriageAxis(g.axis)) {
          const double tol = std::max(s.resolution / 2, IsRotary(g.axis) ? 1e-6 : 1e-4);
          if (std::abs(t[Idx(g.axis)] - (g.profile.target() + errors_[Idx(g.axis)])) > tol) {
            done = false;
            break;
          }
        }
      }
      if (done) {
        result.termination =
            motion.gripped || motion.clamped ? Termination::kForce : Termination::kPosition;
        break;
      }
    }
    if (TimeSeconds() - result.start_time_s >= options_.max_motion_s) {
      result.termination = Termination::kTime;
      break;
    }
    Step(&motion);
    bool perceptible = false;
    for (std::size_t i = 0; i < moving.size(); ++i) {
      if (std::abs(Reading(moving[i]) - anchor[i]) > still) perceptible = true;
    }
    if (perceptible) {
      for (std::size_t i = 0; i < moving.size(); ++i) anchor[i] = Reading(moving[i]);
      anchor_time = TimeSeconds();
    } else if (TimeSeconds() - anchor_time >= robot_.time_limit_s - dt / 2) {
      result.termination = Termination::kTime;
      break;
    }
  }
  // A motion that ended early holds where the arm is, not where the profile was going.
  for (const Motion::Goal& g : motion.goals) {
    const std::size_t a = Idx(g.axis);
    if (IsCarriageAxis(g.axis)) cmd_[a] = carriage_true_[a] - errors_[a];
  }
  result.end = ReadAxes();
  result.forces = reading_;
  result.end_time_s = TimeSeconds();
  // Stopped by the wrist's reading before touching anything new (at once, or as a contact it began
  // in sprang back): the contacts it began in are what it met.
  if (result.termination == Termination::kForce && motion.contacts.empty()) {
    motion.contacts = motion.at_start;
  }

  last_contacts_.clear();
  for (const auto& [key, seen] : motion.contacts) {
    ObservedContact oc;
    oc.a = world_->SurfaceName(key.first);
    oc.b = world_->SurfaceName(key.second);
    oc.max_force_n = seen.max_force;
    oc.axes_at_first = seen.axes;
    oc.readings_at_first = seen.readings;
    oc.first_time_s = seen.first_time;
    last_contacts_.push_back(std::move(oc));
  }
  std::sort(last_contacts_.begin(), last_contacts_.end(),
            [](const ObservedContact& x, const ObservedContact& y) {
              return x.first_time_s < y.first_time_s ||
                     (x.first_time_s == y.first_time_s && std::tie(x.a, x.b) < std::tie(y.a, y.b));
            });
  return result;
}

void SimulatedLittleRobot::Hold(double seconds) {
  const long n = std::lround(seconds / options_.world.time_step_s);
  for (long i = 0; i < n; ++i) Step(nullptr);
}

WorldSnapshot SimulatedLittleRobot::Snapshot() const {
  WorldSnapshot s;
  s.time_s = TimeSeconds();
  s.step = world_->step_count();
  for (std::size_t i = 0; i < part_bodies_.size(); ++i) {
    if (part_bodies_[i] < 0) continue;
    BodyPose b;
    b.kind = BodyPose::Kind::kPart;
    b.name = scene_.parts[i].name;
    b.part = static_cast<int>(i);
    b.X_TB = world_->Pose(part_bodies_[i]);
    s.bodies.push_back(std::move(b));
  }
  auto boxes =
      [&](const std::string& name, const RigidTransform& X_TR,
          const std::vector<std::pair<std::string, std::pair<Eigen::Vector3d, RigidTransform>>>&
              list) {
        for (const auto& [box, geo] : list) {
          BodyPose b;
          b.kind = BodyPose::Kind::kBox;
          b.name = box == name ? name : name + "/" + box;
          b.size = geo.first;
          b.X_TB = X_TR * geo.second;
          s.bodies.push_back(std::move(b));
        }
      };
  const HandModel& hm = robot_.hand;
  boxes("HAND", HandPose(),
        {{"WRIST", {hm.wrist_size, hm.X_H_wrist()}},
         {"FINGER+", {hm.finger_size, hm.X_H_finger(+1, g_true_)}},
         {"FINGER-", {hm.finger_size, hm.X_H_finger(-1, g_true_)}}});
  if (scene_.vise) {
    const Vise& v = *scene_.vise;
    boxes("VISE", v.X_TV(vry_true_),
          {{"JAW+", {v.jaw_size, v.X_V_jaw(+1, vg_true_)}},
           {"JAW-", {v.jaw_size, v.X_V_jaw(-1, vg_true_)}}});
    boxes("VISE", RigidTransform(),
          {{"PEDESTAL", {v.pedestal_size, RigidTransform(v.pedestal_center_T)}}});
  }
  for (const Fixture& f : scene_.fixtures) {
    boxes("FIXTURE", RigidTransform(), {{f.name, {f.size, f.X_TF}}});
  }
  boxes("TABLE", RigidTransform(), {{"TABLE", {scene_.table.size, scene_.table.X_T_box()}}});
  const double dt = options_.world.time_step_s;
  auto add = [&](const Contact& c, bool riding) {
    if (c.normal_impulse_ns <= 0) return;
    ContactRecord r;
    r.a = world_->SurfaceName(c.a);
    r.b = world_->SurfaceName(c.b);
    r.point_T = c.point_T;
    r.normal_T = c.normal_T;
    r.force_n = c.normal_impulse_ns / dt;
    r.distance_in = c.distance_in;
    r.riding = riding;
    s.contacts.push_back(std::move(r));
  };
  for (const Contact& c : world_->contacts()) add(c, false);
  for (const Contact& c : world_->riding_contacts()) add(c, true);
  s.true_axes = TrueAxes();
  s.axis_readings = ReadAxes();
  s.true_forces = true_forces_;
  s.reading = reading_;
  return s;
}

}  // namespace lama
