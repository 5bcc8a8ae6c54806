#include "robots/kinematic_robot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/common/error.h"
#include "engine/common/units.h"

namespace lama {
namespace {

constexpr Axis kDimAxis[4] = {Axis::kX, Axis::kY, Axis::kZ, Axis::kRZ};

std::size_t At(Axis a) { return static_cast<std::size_t>(a); }

// Dimension of an axis in the obstacle space, or -1.
int DimOf(Axis a) {
  for (int d = 0; d < 4; ++d) {
    if (kDimAxis[d] == a) return d;
  }
  return -1;
}

AxisValues Lerp(const AxisValues& a, const AxisValues& b, double t) {
  AxisValues out;
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = a[i] + t * (b[i] - a[i]);
  return out;
}

// Whether the segment from p to q (in obstacle space) meets the closed box.
bool SegmentMeetsBox(const AxisValues& p, const AxisValues& q, const KinematicObstacle& o) {
  double t0 = 0.0;
  double t1 = 1.0;
  for (int d = 0; d < 4; ++d) {
    const double a = p[At(kDimAxis[d])];
    const double delta = q[At(kDimAxis[d])] - a;
    const double lo = o.min[static_cast<std::size_t>(d)];
    const double hi = o.max[static_cast<std::size_t>(d)];
    if (std::abs(delta) < 1e-15) {
      if (a < lo || a > hi) return false;
      continue;
    }
    double ta = (lo - a) / delta;
    double tb = (hi - a) / delta;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

double ChannelForce(const ForceReading& f, int dim) {
  switch (dim) {
    case 0:
      return f.x;
    case 1:
      return f.y;
    case 2:
      return f.z;
    default:
      return f.r;
  }
}

// Deterministic uniform in [-1, 1) from a 64-bit generator (no distribution objects, whose
// output differs between standard libraries).
double UniformSigned(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53 * 2.0 - 1.0;
}

}  // namespace

KinematicRobot::KinematicRobot(RobotModel model, const AxisValues& start,
                               std::vector<KinematicObstacle> obstacles,
                               const KinematicOptions& options)
    : model_(std::move(model)),
      options_(options),
      q_(start),
      base_obstacles_(std::move(obstacles)) {
  error_.fill(0.0);
  if (options_.positioning_error) {
    std::mt19937_64 rng(options_.seed);
    for (int i = 0; i < kAxisCount; ++i) {
      const AxisSpec& s = model_.axis(static_cast<Axis>(i));
      const double u = UniformSigned(rng);  // drawn for every axis so the sequence is stable
      if (s.present) error_[static_cast<std::size_t>(i)] = u * s.accuracy;
    }
  }
  // The hidden error is the difference between where the controller thinks the hand is and
  // where it is: start the readings at the nominal start.
  for (int i = 0; i < kAxisCount; ++i) {
    q_[static_cast<std::size_t>(i)] += error_[static_cast<std::size_t>(i)];
  }
  RefreshObstacles();
}

void KinematicRobot::SetObstacleSource(ObstacleSource source) {
  source_ = std::move(source);
  source_key_.reset();
  RefreshObstacles();
}

void KinematicRobot::AddObstacle(KinematicObstacle obstacle) {
  extra_obstacles_.push_back(std::move(obstacle));
  source_key_.reset();
  RefreshObstacles();
}

void KinematicRobot::RefreshObstacles() {
  const std::array<double, 4> key = {q_[At(Axis::kRZ)], q_[At(Axis::kG)], q_[At(Axis::kVG)],
                                     q_[At(Axis::kVRY)]};
  if (source_key_ && *source_key_ == key) {
    contact_of_obstacle_.assign(obstacles_.size(), -1);
    return;
  }
  source_key_ = key;
  obstacles_ = source_ ? source_(q_) : base_obstacles_;
  obstacles_.insert(obstacles_.end(), extra_obstacles_.begin(), extra_obstacles_.end());
  contact_of_obstacle_.assign(obstacles_.size(), -1);
}

double KinematicRobot::Quantize(Axis a, double v) const {
  const double res = model_.axis(a).resolution;
  if (res <= 0) return v + 0.0;
  const double steps = std::round(v / res);
  // 0.001 in: divide by 1000 rather than multiply by 0.001, so that readings print as 1.9 and
  // not 1.9000000000000001.
  const double per_unit = std::round(1.0 / res);
  if (std::abs(per_unit * res - 1.0) < 1e-12) return steps / per_unit + 0.0;
  return steps * res + 0.0;
}

AxisValues KinematicRobot::ReadAxes() const { return ReadingsOf(q_); }

AxisValues KinematicRobot::ReadingsOf(const AxisValues& q) const {
  AxisValues out{};
  for (int i = 0; i < kAxisCount; ++i) {
    const Axis a = static_cast<Axis>(i);
    if (!model_.HasAxis(a)) continue;
    const auto k = static_cast<std::size_t>(i);
    out[k] = Quantize(a, q[k] - error_[k]);
  }
  return out;
}

KinematicRobot::Touch KinematicRobot::TouchOf(const KinematicObstacle& o,
                                              const AxisValues& q) const {
  Touch best;
  for (int d = 0; d < 4; ++d) {
    const double p = q[At(kDimAxis[d])];
    if (!(p > o.min[static_cast<std::size_t>(d)] && p < o.max[static_cast<std::size_t>(d)])) {
      return Touch{};
    }
  }
  best.force = kUnbounded;
  for (int d = 0; d < 4; ++d) {
    const double p = q[At(kDimAxis[d])];
    const double k = d == 3 ? o.torsional_stiffness : o.stiffness;
    const double lo = o.min[static_cast<std::size_t>(d)];
    const double hi = o.max[static_cast<std::size_t>(d)];
    if (std::isfinite(lo) && (p - lo) * k < best.force) best = Touch{d, +1, (p - lo) * k};
    if (std::isfinite(hi) && (hi - p) * k < best.force) best = Touch{d, -1, (hi - p) * k};
  }
  if (best.dim < 0) return Touch{};  // an unbounded box: no face to push on
  return best;
}

ForceReading KinematicRobot::ForceAt(const AxisValues& q) const {
  double f[4] = {0, 0, 0, 0};
  for (const KinematicObstacle& o : obstacles_) {
    const Touch t = TouchOf(o, q);
    if (t.dim >= 0) f[t.dim] += t.sign * t.force;
  }
  ForceReading out;
  out.x = f[0];
  out.y = f[1];
  out.z = f[2];
  out.r = f[3];
  return out;
}

ForceReading KinematicRobot::ReadForces() { return ForceAt(q_); }

bool KinematicRobot::Stalled(const ForceReading& f) const {
  return std::abs(f.x) > options_.stall_force_n || std::abs(f.y) > options_.stall_force_n ||
         std::abs(f.z) > options_.stall_force_n || std::abs(f.r) > options_.stall_torque_nm;
}

void KinematicRobot::NoteContacts(const AxisValues& q, double time_s) {
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const KinematicObstacle& o = obstacles_[i];
    const Touch t = TouchOf(o, q);
    if (t.dim < 0) continue;
    if (contact_of_obstacle_[i] < 0) {
      ObservedContact c;
      const std::size_t face =
          t.dim < 3 ? static_cast<std::size_t>(2 * t.dim + (t.sign > 0 ? 0 : 1)) : 6;
      c.a = o.a;
      c.b = o.b;
      if (face < 6 && !o.a_feature[face].empty()) c.a += "/" + o.a_feature[face];
      if (face < 6 && !o.b_feature[face].empty()) c.b += "/" + o.b_feature[face];
      c.axes_at_first = q;
      c.readings_at_first = ReadingsOf(q);
      c.first_time_s = time_s;
      contact_of_obstacle_[i] = static_cast<int>(contacts_.size());
      contacts_.push_back(std::move(c));
    }
    ObservedContact& c = contacts_[static_cast<std::size_t>(contact_of_obstacle_[i])];
    c.max_force_n = std::max(c.max_force_n, t.force);
  }
}

MotionResult KinematicRobot::Move(const MotionRequest& req) {
  for (const AxisGoal& g : req.goals) {
    if (!model_.HasAxis(g.axis)) {
      throw InputError(req.source,
                       "robot " + model_.name + " has no axis " + std::string(ToString(g.axis)));
    }
    const AxisSpec& s = model_.axis(g.axis);
    if (!std::isfinite(g.target) || g.target < s.min - 1e-9 || g.target > s.max + 1e-9) {
      throw InputError(req.source, fmt::format("target {} = {:.6g} is outside the travel [{:.6g}, "
                                               "{:.6g}]",
                                               ToString(g.axis), g.target, s.min, s.max));
    }
  }
  for (const ForceServo& s : req.servos) {
    if (DimOf(s.axis) < 0 || !model_.HasAxis(s.axis)) {
      throw InputError(req.source, "cannot servo axis " + std::string(ToString(s.axis)) +
                                       " to a force: it has no force channel");
    }
  }
  RefreshObstacles();
  contacts_.clear();

  MotionResult r;
  r.start = ReadAxes();
  r.start_time_s = time_s_;
  const AxisValues q0 = q_;
  AxisValues qT = q_;
  double duration = 0.0;
  double translation = 0.0;
  double rotation = 0.0;
  for (const AxisGoal& g : req.goals) {
    qT[At(g.axis)] = g.target + error_[At(g.axis)];
    const double delta = std::abs(qT[At(g.axis)] - q0[At(g.axis)]);
    const double speed = model_.axis(g.axis).max_speed > 0 ? model_.axis(g.axis).max_speed : 1.0;
    duration = std::max(duration, delta / speed);
    const int d = DimOf(g.axis);
    if (d >= 0 && d < 3) translation = std::max(translation, delta);
    if (d == 3) rotation = std::max(rotation, delta);
  }
  const auto stop = [&](const ForceReading& f) {
    return req.stop_when.has_value() && req.stop_when->Evaluate(f, 0.0);
  };
  const auto finish = [&](Termination t, double elapsed) {
    time_s_ += elapsed;
    r.termination = t;
    r.end = ReadAxes();
    r.forces = ForceAt(q_);
    r.end_time_s = time_s_;
    return r;
  };

  NoteContacts(q0, time_s_);
  if (stop(ForceAt(q0))) return finish(Termination::kForce, 0.0);

  bool touches = !req.servos.empty();
  for (const KinematicObstacle& o : obstacles_) touches = touches || SegmentMeetsBox(q0, qT, o);
  if (!touches) {
    q_ = qT;
    return finish(Termination::kPosition, duration);
  }

  double servo_speed = 0.0;
  for (const ForceServo& s : req.servos) {
    servo_speed = std::max(servo_speed, model_.axis(s.axis).max_speed);
  }
  double steps = std::max({1.0, std::ceil(translation / options_.step_in),
                           std::ceil(rotation / options_.step_rad),
                           std::ceil(servo_speed * duration / options_.step_in)});
  steps = std::min(steps, 2e6);
  const int n = static_cast<int>(steps);
  const double dt = duration / n;
  AxisValues prev = q0;
  for (int i = 1; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    AxisValues q = prev;
    for (const AxisGoal& g : req.goals) {
      q[At(g.axis)] = q0[At(g.axis)] + s * (qT[At(g.axis)] - q0[At(g.axis)]);
    }
    for (const ForceServo& sv : req.servos) {
      // Quasi-static force servo: a Newton step on the (piecewise linear) force along the axis,
      // at most the axis's speed.
      const int d = DimOf(sv.axis);
      const double now = ChannelForce(ForceAt(q), d);
      double slope = 0.0;
      for (const KinematicObstacle& o : obstacles_) {
        const Touch t = TouchOf(o, q);
        if (t.dim == d) slope += d == 3 ? o.torsional_stiffness : o.stiffness;
      }
      const double err = sv.force - now;
      const double limit = model_.axis(sv.axis).max_speed * dt;
      double du = 0.0;
      if (std::abs(err) > 1e-12) du = slope > 0 ? err / slope : (err > 0 ? limit : -limit);
      du = std::clamp(du, -limit, limit);
      const AxisSpec& as = model_.axis(sv.axis);
      q[At(sv.axis)] = std::clamp(q[At(sv.axis)] + du, as.min + error_[At(sv.axis)],
                                  as.max + error_[At(sv.axis)]);
    }
    const ForceReading f = ForceAt(q);
    if (stop(f) || Stalled(f)) {
      // The first point of this step where the motion ends, by bisection: forces are piecewise
      // linear in position, so this finds the contact to far below the resolution.
      double lo = 0.0;
      double hi = 1.0;
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi);
        const ForceReading fm = ForceAt(Lerp(prev, q, mid));
        if (stop(fm) || Stalled(fm)) {
          hi = mid;
        } else {
          lo = mid;
        }
      }
      q_ = Lerp(prev, q, hi);
      const double elapsed = dt * (i - 1 + hi);
      NoteContacts(q_, time_s_ + elapsed);
      if (stop(ForceAt(q_))) return finish(Termination::kForce, elapsed);
      // Stalled: no perceptible motion for the time limit (V.3.2).
      return finish(Termination::kTime, elapsed + model_.time_limit_s);
    }
    NoteContacts(q, time_s_ + dt * i);
    prev = q;
  }
  q_ = prev;
  return finish(Termination::kPosition, duration);
}

std::vector<RigidTransform> KinematicRobot::PartPoses() const {
  return poses_ ? poses_(q_) : std::vector<RigidTransform>{};
}

// ---------------------------------------------------------------------------------------------
// From a scenario

namespace {

struct Solid {
  std::string name;  // "PISTON-PIN/PIN", "TABLE", "HAND/FINGER+"
  Primitive primitive;
  RigidTransform X_TC;
};

std::pair<Eigen::Vector3d, Eigen::Vector3d> BoxInT(const Solid& s) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kUnbounded);
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& v : s.primitive.Vertices()) {
    const Eigen::Vector3d p = s.X_TC * v;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

// The feature of a solid whose outward normal is closest to n_T (docs/notation.md's names).
std::string FeatureFacing(const Solid& s, const Eigen::Vector3d& n_T) {
  const Eigen::Vector3d n = s.X_TC.rotation().transpose() * n_T;
  if (s.primitive.is_cylindrical()) {
    if (std::abs(n.z()) >= 0.7) return n.z() > 0 ? "TOP" : "BOTTOM";
    return "SIDE";
  }
  int i = 0;
  n.cwiseAbs().maxCoeff(&i);
  static const char* kPos[3] = {"FRONT", "LEFT", "TOP"};
  static const char* kNeg[3] = {"BACK", "RIGHT", "BOTTOM"};
  return n[i] > 0 ? kPos[i] : kNeg[i];
}

struct SceneSolids {
  std::vector<Solid> fixed;
  std::vector<Solid> moving;  // poses in T for the hand at the given axes
};

RigidTransform ViseFrame(const SceneModel& scene, const AxisValues& q) {
  return scene.vise ? scene.vise->X_TV(q[At(Axis::kVRY)]) : RigidTransform();
}

void AddPartSolids(const SceneModel& scene, int part, const RigidTransform& X_TP,
                   std::vector<Solid>* out) {
  const Part& p = scene.part(part);
  for (const Component& c : p.components) {
    if (c.primitive.is_hole()) continue;
    out->push_back({p.name + "/" + c.name, c.primitive, X_TP * c.X_PC});
  }
}

SceneSolids SolidsAt(const SceneModel& scene, const RobotModel& robot, const AxisValues& q) {
  SceneSolids s;
  const RigidTransform X_TH(RotationZ(q[At(Axis::kRZ)]),
                            Eigen::Vector3d(q[At(Axis::kX)], q[At(Axis::kY)], q[At(Axis::kZ)]));
  s.fixed.push_back(
      {"TABLE", Primitive::Cuboid(scene.table.size.x(), scene.table.size.y(), scene.table.size.z()),
       scene.table.X_T_box()});
  if (scene.vise) {
    const Vise& v = *scene.vise;
    const RigidTransform X_TV = ViseFrame(scene, q);
    for (int side : {+1, -1}) {
      s.fixed.push_back({side > 0 ? "VISE/JAW+" : "VISE/JAW-",
                         Primitive::Cuboid(v.jaw_size.x(), v.jaw_size.y(), v.jaw_size.z()),
                         X_TV * v.X_V_jaw(side, q[At(Axis::kVG)])});
    }
    s.fixed.push_back(
        {"VISE/PEDESTAL",
         Primitive::Cuboid(v.pedestal_size.x(), v.pedestal_size.y(), v.pedestal_size.z()),
         RigidTransform(v.pedestal_center_T)});
  }
  for (const Fixture& f : scene.fixtures) {
    s.fixed.push_back({f.name, Primitive::Cuboid(f.size.x(), f.size.y(), f.size.z()), f.X_TF});
  }
  const HandModel& h = robot.hand;
  const double g = q[At(Axis::kG)];
  for (int side : {+1, -1}) {
    s.moving.push_back({side > 0 ? "HAND/FINGER+" : "HAND/FINGER-",
                        Primitive::Cuboid(h.finger_size.x(), h.finger_size.y(), h.finger_size.z()),
                        X_TH * h.X_H_finger(side, g)});
  }
  s.moving.push_back({"HAND/WRIST",
                      Primitive::Cuboid(h.wrist_size.x(), h.wrist_size.y(), h.wrist_size.z()),
                      X_TH * h.X_H_wrist()});
  for (const Placement& pl : scene.placements) {
    switch (pl.frame) {
      case PlacementFrame::kTable:
        AddPartSolids(scene, pl.part, pl.X_FP, &s.fixed);
        break;
      case PlacementFrame::kVise:
        AddPartSolids(scene, pl.part, ViseFrame(scene, q) * pl.X_FP, &s.fixed);
        break;
      case PlacementFrame::kHand:
        AddPartSolids(scene, pl.part, X_TH * pl.X_FP, &s.moving);
        break;
    }
  }
  return s;
}

std::vector<KinematicObstacle> ObstaclesAt(const SceneModel& scene, const RobotModel& robot,
                                           const KinematicOptions& options, const AxisValues& q) {
  const SceneSolids solids = SolidsAt(scene, robot, q);
  const Eigen::Vector3d p_H(q[At(Axis::kX)], q[At(Axis::kY)], q[At(Axis::kZ)]);
  std::vector<KinematicObstacle> out;
  for (const Solid& m : solids.moving) {
    auto [mlo, mhi] = BoxInT(m);
    mlo -= p_H;
    mhi -= p_H;
    for (const Solid& f : solids.fixed) {
      const auto [flo, fhi] = BoxInT(f);
      KinematicObstacle o;
      o.a = m.name;
      o.b = f.name;
      for (int d = 0; d < 3; ++d) {
        o.min[static_cast<std::size_t>(d)] = flo[d] - mhi[d];
        o.max[static_cast<std::size_t>(d)] = fhi[d] - mlo[d];
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(d);
        o.a_feature[static_cast<std::size_t>(2 * d)] = FeatureFacing(m, e);
        o.b_feature[static_cast<std::size_t>(2 * d)] = FeatureFacing(f, -e);
        o.a_feature[static_cast<std::size_t>(2 * d + 1)] = FeatureFacing(m, -e);
        o.b_feature[static_cast<std::size_t>(2 * d + 1)] = FeatureFacing(f, e);
      }
      o.stiffness = options.stiffness_n_per_in;
      o.torsional_stiffness = options.torsional_stiffness_nm_per_rad;
      out.push_back(std::move(o));
    }
  }
  return out;
}

}  // namespace

std::unique_ptr<KinematicRobot> MakeKinematicRobot(const Scenario& scenario,
                                                   const KinematicOptions& options) {
  const RobotModel& robot = scenario.robot;
  const SceneModel& scene = scenario.scene;
  AxisValues start{};
  for (int i = 0; i < kAxisCount; ++i) {
    const AxisSpec& s = robot.axis(static_cast<Axis>(i));
    if (s.present) start[static_cast<std::size_t>(i)] = s.home;
  }
  if (scene.hand.given) {
    start[At(Axis::kX)] = scene.hand.position_T.x();
    start[At(Axis::kY)] = scene.hand.position_T.y();
    start[At(Axis::kZ)] = scene.hand.position_T.z();
    start[At(Axis::kRZ)] = scene.hand.angle;
    start[At(Axis::kG)] = scene.hand.opening;
  }
  if (scene.vise) {
    if (robot.HasAxis(Axis::kVRY)) start[At(Axis::kVRY)] = scene.vise->angle;
    if (robot.HasAxis(Axis::kVG)) start[At(Axis::kVG)] = scene.vise->opening;
  }
  auto out =
      std::make_unique<KinematicRobot>(robot, start, std::vector<KinematicObstacle>{}, options);
  auto shared_scene = std::make_shared<const SceneModel>(scene);
  auto shared_robot = std::make_shared<const RobotModel>(robot);
  out->SetObstacleSource([shared_scene, shared_robot, options](const AxisValues& q) {
    return ObstaclesAt(*shared_scene, *shared_robot, options, q);
  });
  out->SetPoseSource([shared_scene](const AxisValues& q) {
    const SceneModel& sc = *shared_scene;
    std::vector<RigidTransform> poses(sc.parts.size());
    const RigidTransform X_TH(RotationZ(q[At(Axis::kRZ)]),
                              Eigen::Vector3d(q[At(Axis::kX)], q[At(Axis::kY)], q[At(Axis::kZ)]));
    for (const Placement& pl : sc.placements) {
      RigidTransform X_TF;
      if (pl.frame == PlacementFrame::kVise) X_TF = ViseFrame(sc, q);
      if (pl.frame == PlacementFrame::kHand) X_TF = X_TH;
      poses[static_cast<std::size_t>(pl.part)] = X_TF * pl.X_FP;
    }
    return poses;
  });
  return out;
}

}  // namespace lama
