#include "robots/physics_checks.h"

#include <fmt/format.h>

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <type_traits>

#include "engine/common/error.h"
#include "engine/common/units.h"
#include "robots/simulated_little_robot.h"

namespace lama {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// This thread's CPU time (s).
double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Box3 {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  void Add(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool OverlapsIn(const Box3& o, int axis) const {
    return lo[axis] < o.hi[axis] && o.lo[axis] < hi[axis];
  }
};

// The bounding box in T of a box of half extents h at X_TB.
Box3 BoxAabb(const Eigen::Vector3d& h, const RigidTransform& X_TB) {
  Box3 b;
  for (int i = 0; i < 8; ++i) {
    b.Add(X_TB *
          Eigen::Vector3d(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z()));
  }
  return b;
}

// The bounding box in T of one solid component of a part at X_TP (exact for axis-aligned cuboids
// and for cylinders whose axes lie along T's axes).
Box3 ComponentBox(const Part& part, int component, const RigidTransform& X_TP) {
  const Component& c = part.component(component);
  return BoxAabb(c.primitive.HalfExtents(), X_TP * c.X_PC);
}

Box3 PartBox(const Part& part, const RigidTransform& X_TP) {
  Box3 b;
  for (std::size_t i = 0; i < part.components.size(); ++i) {
    if (part.components[i].primitive.is_hole()) continue;
    const Box3 c = ComponentBox(part, static_cast<int>(i), X_TP);
    b.Add(c.lo);
    b.Add(c.hi);
  }
  return b;
}

// The tightest fit of the scene: a solid cylinder of the part in the vise (the peg) in a
// cylinder-hole of the part in the hand.
struct Fit {
  int peg_part = -1;
  int peg = -1;
  int hole_part = -1;
  int hole = -1;
  int host = -1;  // the hole's host component
  double clearance = std::numeric_limits<double>::infinity();
};

Fit FindFit(const SceneModel& scene) {
  Fit fit;
  for (const Placement& held : scene.placements) {
    if (held.frame != PlacementFrame::kHand) continue;
    for (const Placement& clamped : scene.placements) {
      if (clamped.frame != PlacementFrame::kVise) continue;
      const Part& hp = scene.part(held.part);
      const Part& cp = scene.part(clamped.part);
      for (std::size_t h = 0; h < hp.components.size(); ++h) {
        if (hp.components[h].primitive.type != PrimitiveType::kCylinderHole) continue;
        for (std::size_t p = 0; p < cp.components.size(); ++p) {
          if (cp.components[p].primitive.type != PrimitiveType::kCylinder) continue;
          const double c = hp.components[h].primitive.radius - cp.components[p].primitive.radius;
          if (c > 0 && c < fit.clearance) {
            fit = Fit{clamped.part,        static_cast<int>(p),     held.part,
                      static_cast<int>(h), hp.components[h].parent, c};
          }
        }
      }
    }
  }
  LAMA_CHECK_MSG(fit.peg >= 0, "the scenario has no peg in the vise fitting a hole in the hand");
  return fit;
}

ForceCondition Test(ForceChannel channel, ForceCondition::Op op, double threshold) {
  ForceCondition c;
  c.kind = ForceCondition::Kind::kTest;
  c.channel = channel;
  c.op = op;
  c.threshold = threshold;
  return c;
}

MotionRequest MoveAxis(Axis axis, double target, std::optional<ForceCondition> stop) {
  MotionRequest m;
  m.goals.push_back({axis, target});
  m.stop_when = std::move(stop);
  return m;
}

double Param(const RobotModel& robot, const char* name) {
  const std::optional<double> v = robot.Parameter(name);
  LAMA_CHECK_MSG(v.has_value(), std::string("the robot file has no parameter ") + name);
  return *v;
}

// Positioning and placement errors off, the sensor's noise on: the set-ups are exact so that the
// checks can compare with geometry; the controller still reads noisy forces.
SimulationOptions Exact(const PhysicsCheckOptions& o) {
  SimulationOptions s;
  s.seed = o.seed;
  s.world = o.world;
  s.positioning_error = false;
  s.placement_uncertainty = false;
  s.sensor_noise = true;
  return s;
}

// A free spot of the table: the hand (with the rod) 1.5 in above it, away from vise and parts.
Scenario HandOverTable(const Scenario& s, const Eigen::Vector3d& position) {
  Scenario out = s;
  out.scene.hand.position_T = position;
  out.scene.hand.given = true;
  return out;
}

void Figure(CheckResult* r, const std::string& name, double value) {
  r->figures.push_back({name, value});
}

double Angle(const RigidTransform& a, const RigidTransform& b) {
  const Eigen::Matrix3d R = a.rotation().transpose() * b.rotation();
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0));
}

std::size_t I(Axis a) { return static_cast<std::size_t>(a); }

// Runs `f` (a Move or Hold), adding its wall time to the check's stepping time.
template <typename F>
auto Stepping(CheckResult* r, F&& f) {
  const Clock::time_point t0 = Clock::now();
  const double c0 = CpuSeconds();
  if constexpr (std::is_void_v<decltype(f())>) {
    f();
    r->step_wall_s += Seconds(t0);
    r->step_cpu_s += CpuSeconds() - c0;
  } else {
    auto out = f();
    r->step_wall_s += Seconds(t0);
    r->step_cpu_s += CpuSeconds() - c0;
    return out;
  }
}

// A check in progress: its result and its clock.
struct CheckRun {
  explicit CheckRun(const char* name) : t0(Clock::now()) { r.name = name; }
  // The result, with the simulated time and the wall time since the start.
  CheckResult Done(double sim_s) {
    r.sim_s = sim_s;
    r.wall_s = Seconds(t0);
    return r;
  }
  CheckResult r;
  Clock::time_point t0;
};

}  // namespace

CheckResult CheckTightFit(const Scenario& rod_on_pin, const PhysicsCheckOptions& options) {
  CheckRun run("tight_fit");
  CheckResult& r = run.r;
  auto robot = MakeSimulatedLittleRobot(rod_on_pin, Exact(options));
  const SceneModel& scene = robot->scene();
  const Fit fit = FindFit(scene);
  const Part& held = scene.part(fit.hole_part);
  // Full engagement: the held part travels along -x over the peg until it meets the vise's jaws.
  const RigidTransform X_TR0 = robot->PartPoses()[static_cast<std::size_t>(fit.hole_part)];
  double full = std::numeric_limits<double>::infinity();
  for (const BodyPose& b : robot->Snapshot().bodies) {
    if (b.name != "VISE/JAW+" && b.name != "VISE/JAW-") continue;
    const Box3 jaw = BoxAabb(b.size / 2, b.X_TB);
    for (std::size_t c = 0; c < held.components.size(); ++c) {
      if (held.components[c].primitive.is_hole()) continue;
      const Box3 comp = ComponentBox(held, static_cast<int>(c), X_TR0);
      if (comp.OverlapsIn(jaw, 1) && comp.OverlapsIn(jaw, 2))
        full = std::min(full, comp.lo.x() - jaw.hi.x());
    }
  }
  LAMA_CHECK(std::isfinite(full));
  const double push = Param(robot->model(), "inserting-force");
  const double detect = Param(robot->model(), "detect-contact");
  // Onto the pin by a quarter of the hole's length, guarded (the peg-in-hole's first part, Fig
  // 5.3) ...
  const double face = ComponentBox(held, fit.host, X_TR0).lo.x();
  const double tip = ComponentBox(scene.part(fit.peg_part), fit.peg,
                                  robot->PartPoses()[static_cast<std::size_t>(fit.peg_part)])
                         .hi.x();
  const double entry = face - tip + 0.25 * held.component(fit.hole).primitive.length;
  const MotionResult enter = Stepping(&r, [&] {
    return robot->Move(MoveAxis(Axis::kX, robot->ReadAxes()[I(Axis::kX)] - entry,
                                Test(ForceChannel::kX, ForceCondition::Op::kLess, -detect)));
  });
  // ... then PUSH-INTO: along x with the force as the goal, y and z servoed to zero force.
  MotionRequest m = MoveAxis(Axis::kX, robot->ReadAxes()[I(Axis::kX)] - (full - entry) - 0.05,
                             Test(ForceChannel::kX, ForceCondition::Op::kLess, -push));
  m.servos = {{Axis::kY, 0.0}, {Axis::kZ, 0.0}};
  const MotionResult res = Stepping(&r, [&] { return robot->Move(m); });
  const RigidTransform X_TR1 = robot->PartPoses()[static_cast<std::size_t>(fit.hole_part)];
  const double depth = X_TR0.translation().x() - X_TR1.translation().x();
  const double error = std::abs(depth - full);
  r.pass = enter.termination == Termination::kPosition && res.termination == Termination::kForce &&
           error <= 0.002;
  r.labels.push_back({"entry_termination", ToString(enter.termination)});
  Figure(&r, "clearance_in", fit.clearance);
  Figure(&r, "depth_in", depth);
  Figure(&r, "full_engagement_in", full);
  Figure(&r, "depth_error_in", error);
  Figure(&r, "push_force_n", push);
  Figure(&r, "end_xforce_n", res.forces.x);
  Figure(&r, "duration_s", res.end_time_s - res.start_time_s);
  r.labels.push_back({"termination", ToString(res.termination)});
  r.summary = fmt::format(
      "entered by {}; pushed in to depth {:.4f} in of {:.4f} in full engagement (error {:.5f} in, "
      "limit 0.002), ended by {}",
      ToString(enter.termination), depth, full, error, ToString(res.termination));
  return run.Done(robot->TimeSeconds());
}

CheckResult CheckRimLanding(const Scenario& rod_on_pin, const PhysicsCheckOptions& options) {
  CheckRun run("rim_landing");
  CheckResult& r = run.r;
  const Fit fit = FindFit(rod_on_pin.scene);
  // Three clearances off to the side, no search.
  Scenario s = rod_on_pin;
  const double offset = 3 * fit.clearance;
  if (!s.scene.hand.given) s.scene.hand.position_T = Eigen::Vector3d(0, 0, 3);
  s.scene.hand.given = true;
  s.scene.hand.position_T.y() += offset;
  auto robot = MakeSimulatedLittleRobot(s, Exact(options));
  const SceneModel& scene = robot->scene();
  auto face_and_tip = [&] {
    const std::vector<RigidTransform> poses = robot->PartPoses();
    const double face = ComponentBox(scene.part(fit.hole_part), fit.host,
                                     poses[static_cast<std::size_t>(fit.hole_part)])
                            .lo.x();
    const double tip = ComponentBox(scene.part(fit.peg_part), fit.peg,
                                    poses[static_cast<std::size_t>(fit.peg_part)])
                           .hi.x();
    return std::make_pair(face, tip);
  };
  const auto [face0, tip0] = face_and_tip();
  const double x_rim = robot->TrueAxes()[I(Axis::kX)] - (face0 - tip0);
  const double detect = Param(robot->model(), "detect-contact");
  const MotionResult res = Stepping(&r, [&] {
    return robot->Move(MoveAxis(Axis::kX, x_rim - 0.1,
                                Test(ForceChannel::kX, ForceCondition::Op::kLess, -detect)));
  });
  const auto [face1, tip1] = face_and_tip();
  const double inside = tip1 - face1;  // how far the peg's tip is past the hole's face
  const double error = std::abs(res.end[I(Axis::kX)] - x_rim);
  r.pass = res.termination == Termination::kForce && error <= 0.001 && inside <= fit.clearance;
  Figure(&r, "offset_in", offset);
  Figure(&r, "rim_x_in", x_rim);
  Figure(&r, "end_x_in", res.end[I(Axis::kX)]);
  Figure(&r, "height_error_in", error);
  Figure(&r, "inside_in", inside);
  Figure(&r, "end_xforce_n", res.forces.x);
  r.labels.push_back({"termination", ToString(res.termination)});
  r.summary = fmt::format(
      "offset {:.4f} in: ended by {} at x {:.4f} in, {:.5f} in from the rim "
      "(limit 0.001), peg {:.5f} in into the hole",
      offset, ToString(res.termination), res.end[I(Axis::kX)], error, inside);
  return run.Done(robot->TimeSeconds());
}

namespace {

// Where the table touch and overforce checks hold the rod: over a free spot of the table.
const Eigen::Vector3d kOverTable(-1.0, 1.0, 1.5);

}  // namespace

CheckResult CheckTableTouch(const Scenario& rod_on_pin, const PhysicsCheckOptions& options) {
  CheckRun run("table_touch");
  CheckResult& r = run.r;
  auto robot = MakeSimulatedLittleRobot(HandOverTable(rod_on_pin, kOverTable), Exact(options));
  const int part = robot->Grip().part;
  LAMA_CHECK(part >= 0);
  const double low =
      PartBox(robot->scene().part(part), robot->PartPoses()[static_cast<std::size_t>(part)]).lo.z();
  const double z_contact = robot->TrueAxes()[I(Axis::kZ)] - low;  // the table's top is z = 0
  const double detect = Param(robot->model(), "detect-contact");
  const MotionResult res = Stepping(&r, [&] {
    return robot->Move(MoveAxis(Axis::kZ,
                                std::max(robot->model().axis(Axis::kZ).min, z_contact - 0.1),
                                Test(ForceChannel::kZ, ForceCondition::Op::kLess, -detect)));
  });
  const double error = std::abs(res.end[I(Axis::kZ)] - z_contact);
  r.pass = res.termination == Termination::kForce && error <= 0.001;
  Figure(&r, "contact_z_in", z_contact);
  Figure(&r, "end_z_in", res.end[I(Axis::kZ)]);
  Figure(&r, "height_error_in", error);
  Figure(&r, "end_zforce_n", res.forces.z);
  r.labels.push_back({"termination", ToString(res.termination)});
  r.summary = fmt::format(
      "ended by {} at z {:.4f} in, {:.5f} in from the contact height {:.4f} "
      "(limit 0.001)",
      ToString(res.termination), res.end[I(Axis::kZ)], error, z_contact);
  return run.Done(robot->TimeSeconds());
}

CheckResult CheckOverforce(const Scenario& rod_on_pin, const PhysicsCheckOptions& options) {
  CheckRun run("overforce");
  CheckResult& r = run.r;
  SimulationOptions sim = Exact(options);
  double deepest = 0.0;  // most negative distance of any contact with the table
  double peak = 0.0;
  sim.snapshot_every_steps = 1;
  sim.on_snapshot = [&](const WorldSnapshot& s) {
    for (const ContactRecord& c : s.contacts) {
      if (c.a.rfind("TABLE/", 0) == 0 || c.b.rfind("TABLE/", 0) == 0)
        deepest = std::min(deepest, c.distance_in);
    }
    peak = std::max(peak, std::abs(s.reading.z));
  };
  auto robot = MakeSimulatedLittleRobot(HandOverTable(rod_on_pin, kOverTable), sim);
  const double range = robot->model().sensor.force_range_n;
  // A guard above anything the sensor can read, let alone what the table pushes back with.
  const MotionResult res = Stepping(&r, [&] {
    return robot->Move(
        MoveAxis(Axis::kZ, robot->model().axis(Axis::kZ).min,
                 Test(ForceChannel::kZ, ForceCondition::Op::kLess, -(range + 10.0))));
  });
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < robot->scene().parts.size(); ++i) {
    if (!robot->PartPresent(static_cast<int>(i))) continue;
    lowest = std::min(lowest, PartBox(robot->scene().parts[i], robot->PartPoses()[i]).lo.z());
  }
  for (const BodyPose& b : robot->Snapshot().bodies) {
    if (b.name.rfind("HAND/", 0) == 0)
      lowest = std::min(lowest, BoxAabb(b.size / 2, b.X_TB).lo.z());
  }
  r.pass = res.termination == Termination::kTime && -deepest <= 0.001 && lowest >= -0.001;
  Figure(&r, "guard_n", range + 10.0);
  Figure(&r, "peak_zforce_n", peak);
  Figure(&r, "max_penetration_in", -deepest);
  Figure(&r, "lowest_point_in", lowest);
  Figure(&r, "grip_slip_in", robot->Grip().slip_in);
  r.labels.push_back({"termination", ToString(res.termination)});
  r.summary = fmt::format(
      "ended by {}, peak |zforce| {:.1f} N, deepest penetration into the table "
      "{:.6f} in, lowest point {:.5f} in",
      ToString(res.termination), peak, -deepest, lowest);
  return run.Done(robot->TimeSeconds());
}

namespace {

// A block on the table by the held part's small end, at `gap` from it along `direction` (+-x, +-y
// or -z). Beside it, its top is below the small end's centre plus 0.6 of its radius (clear of the
// bar above); under it, its top is `gap` below the small end.
Scenario WithBlock(const Scenario& s, const Eigen::Vector3d& hand, const Eigen::Vector3d& direction,
                   double gap) {
  Scenario out = HandOverTable(s, hand);
  SimulationOptions exact;
  exact.noise = false;
  auto probe = MakeSimulatedLittleRobot(out, exact);
  const Fit fit = FindFit(probe->scene());
  const Part& held = probe->scene().part(fit.hole_part);
  const RigidTransform X_TP = probe->PartPoses()[static_cast<std::size_t>(fit.hole_part)];
  const Box3 end = ComponentBox(held, fit.host, X_TP);
  const Eigen::Vector3d center = (end.lo + end.hi) / 2;
  const double radius = held.component(fit.host).primitive.radius;
  Fixture block;
  block.name = "BLOCK";
  block.material = s.scene.table.material;
  if (direction.z() < -0.5) {
    const double top = end.lo.z() - gap;
    block.size = Eigen::Vector3d(0.3, 0.3, top);
    block.X_TF = RigidTransform(Eigen::Vector3d(center.x(), center.y(), top / 2));
  } else {
    const double top = center.z() + 0.6 * radius;
    block.size = Eigen::Vector3d(0.3, 0.3, top);
    const int axis = std::abs(direction.x()) > 0.5 ? 0 : 1;
    Eigen::Vector3d c(center.x(), center.y(), top / 2);
    const double face = direction[axis] > 0 ? end.hi[axis] + gap : end.lo[axis] - gap;
    c[axis] = face + direction[axis] * block.size[axis] / 2;
    block.X_TF = RigidTransform(c);
  }
  out.scene.fixtures.push_back(block);
  return out;
}

}  // namespace

CheckResult CheckForceReading(const Scenario& rod_on_pin, const PhysicsCheckOptions& options) {
  CheckRun run("force_reading");
  CheckResult& r = run.r;
  const Scenario s =
      WithBlock(rod_on_pin, Eigen::Vector3d(-1.0, -0.5, 1.5), -Eigen::Vector3d::UnitZ(), 0.05);
  auto robot = MakeSimulatedLittleRobot(s, Exact(options));
  const double push = Param(robot->model(), "inserting-force");
  // Push the small end down on the block with a force servo on z until nothing moves.
  MotionRequest m;
  m.servos = {{Axis::kZ, -push}};
  const MotionResult res = Stepping(&r, [&] { return robot->Move(m); });
  // Average the readings and the true force on the block over the next 0.25 s.
  const int n = static_cast<int>(std::lround(0.25 / options.world.time_step_s));
  double read = 0.0;
  double truth = 0.0;
  const double dt = options.world.time_step_s;
  int block_body = -1;
  for (int b = 0; b < robot->world().body_count(); ++b) {
    if (robot->world().body_name(b) == "FIXTURE") block_body = b;
  }
  for (int i = 0; i < n; ++i) {
    Stepping(&r, [&] { robot->Hold(dt); });
    read += robot->ReadForces().z;
    for (const physics::Contact& c : robot->world().contacts()) {
      // The force on the block is minus the impulse on the other side.
      if (c.b.body == block_body) truth += c.impulse_on_a_ns.z() / dt;
      if (c.a.body == block_body) truth -= c.impulse_on_a_ns.z() / dt;
    }
  }
  read /= n;
  truth = -truth / n;  // the force on the block
  const double want = -push;
  // The block carries the hand's push and the held part's weight.
  const int held = robot->Grip().part;
  const double weight = robot->scene().PartMass(held).mass_kg * kStandardGravity;
  const double read_error = std::abs(read - want) / push;
  const double true_error = std::abs(truth - (want - weight)) / push;
  r.pass = read_error <= 0.05 && true_error <= 0.05;
  Figure(&r, "commanded_n", want);
  Figure(&r, "mean_reading_n", read);
  Figure(&r, "reading_error", read_error);
  Figure(&r, "part_weight_n", weight);
  Figure(&r, "block_force_n", truth);
  Figure(&r, "block_error", true_error);
  r.labels.push_back({"termination", ToString(res.termination)});
  r.summary = fmt::format(
      "commanded {:.3f} N along z: read {:.4f} N ({:.2f}%); the block felt {:.4f} N, the push and "
      "the part's weight {:.4f} N within {:.2f}%; limit 5%",
      want, read, 100 * read_error, truth, weight, 100 * true_error);
  return run.Done(robot->TimeSeconds());
}

CheckResult CheckNoise(const Scenario& rod_on_pin, const PhysicsCheckOptions& options) {
  CheckRun run("noise");
  CheckResult& r = run.r;
  auto robot = MakeSimulatedLittleRobot(HandOverTable(rod_on_pin, kOverTable), Exact(options));
  const ForceSensorModel& model = robot->model().sensor;
  const double dt = options.world.time_step_s;
  Stepping(&r, [&] { robot->Hold(0.05); });
  const int n = 1000;
  double sum[4] = {0, 0, 0, 0};
  double sq[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; ++i) {
    Stepping(&r, [&] { robot->Hold(dt); });
    const ForceReading f = robot->ReadForces();
    const ForceReading t = robot->TrueForces();
    const double d[4] = {f.x - t.x, f.y - t.y, f.z - t.z, f.r - t.r};
    for (int k = 0; k < 4; ++k) {
      sum[k] += d[k];
      sq[k] += d[k] * d[k];
    }
  }
  const ForceReading bias = robot->sensor_bias();
  const double want_mean[4] = {bias.x, bias.y, bias.z, 0.0};
  const double sigma[4] = {model.force_noise_sigma_n, model.force_noise_sigma_n,
                           model.force_noise_sigma_n, model.torque_noise_sigma_nm};
  const char* names[4] = {"x", "y", "z", "r"};
  r.pass = true;
  double worst_mean = 0.0;
  double worst_sd = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double mean = sum[k] / n;
    const double sd = std::sqrt(std::max(0.0, sq[k] / n - mean * mean) * n / (n - 1));
    const double mean_error = std::abs(mean - want_mean[k]) / sigma[k];
    const double sd_error = std::abs(sd - sigma[k]) / sigma[k];
    worst_mean = std::max(worst_mean, mean_error);
    worst_sd = std::max(worst_sd, sd_error);
    if (mean_error > 0.1 || sd_error > 0.1) r.pass = false;
    Figure(&r, std::string("mean_") + names[k], mean);
    Figure(&r, std::string("bias_") + names[k], want_mean[k]);
    Figure(&r, std::string("std_") + names[k], sd);
    Figure(&r, std::string("sigma_") + names[k], sigma[k]);
  }
  Figure(&r, "samples", n);
  Figure(&r, "worst_relative_error", std::max(worst_mean, worst_sd));
  Figure(&r, "worst_mean_error", worst_mean);
  Figure(&r, "worst_std_error", worst_sd);
  r.summary = fmt::format(
      "{} samples at rest: means within {:.1f}% of sigma of the drawn bias, "
      "standard deviations within {:.1f}% of sigma (limit 10%)",
      n, 100 * worst_mean, 100 * worst_sd);
  return run.Done(robot->TimeSeconds());
}

CheckResult CheckSlip(const Scenario& rod_on_pin, const PhysicsCheckOptions& options) {
  CheckRun run("slip");
  CheckResult& r = run.r;
  const Scenario s =
      WithBlock(rod_on_pin, Eigen::Vector3d(-1.0, -1.0, 1.5), Eigen::Vector3d::UnitY(), 0.05);
  SimulationOptions sim = Exact(options);
  double peak = 0.0;
  sim.snapshot_every_steps = 1;
  sim.on_snapshot = [&](const WorldSnapshot& w) { peak = std::max(peak, w.reading.y); };
  auto robot = MakeSimulatedLittleRobot(s, sim);
  const GripStatus g0 = robot->Grip();
  LAMA_CHECK(g0.part >= 0);
  // Predicted load at which the part slips (V.2.3, Fig 5.9): the fingers' friction torque about
  // the closing direction over the lever from the patch's centre down to the block's push at the
  // small end's centre height, or their friction along the faces, whichever is less.
  const Fit fit = FindFit(robot->scene());
  const Box3 end = ComponentBox(robot->scene().part(fit.hole_part), fit.host,
                                robot->PartPoses()[static_cast<std::size_t>(fit.hole_part)]);
  const double lever = (robot->HandPose() * g0.center_H).z() - (end.lo.z() + end.hi.z()) / 2;
  const double lever_m = lever * 0.0254;
  const double predicted = std::min(g0.force_limit_n, g0.torque_limit_nm / lever_m);
  auto turned = [&] { return Angle(g0.X_HP_at_grip, robot->Grip().X_HP); };

  // Below the limit: half of it, held by a force servo until nothing moves.
  MotionRequest low;
  low.servos = {{Axis::kY, 0.5 * predicted}};
  Stepping(&r, [&] { robot->Move(low); });
  const double turn_low = turned();
  const double peak_low = peak;
  // Beyond it: push 0.15 in further, guarded well above the predicted load.
  const MotionResult high = Stepping(&r, [&] {
    return robot->Move(
        MoveAxis(Axis::kY, robot->ReadAxes()[I(Axis::kY)] + 0.15,
                 Test(ForceChannel::kY, ForceCondition::Op::kGreater, 3.0 * predicted)));
  });
  const double turn_high = turned();
  r.pass = turn_low < 1e-3 && turn_high > 0.02;
  Figure(&r, "predicted_slip_force_n", predicted);
  Figure(&r, "lever_in", lever);
  Figure(&r, "low_push_n", 0.5 * predicted);
  Figure(&r, "turn_at_low_push_rad", turn_low);
  Figure(&r, "peak_yforce_low_n", peak_low);
  Figure(&r, "peak_yforce_n", peak);
  Figure(&r, "turn_rad", turn_high);
  Figure(&r, "grip_slip_rad", robot->Grip().slip_rad);
  r.labels.push_back({"termination", ToString(high.termination)});
  r.summary = fmt::format(
      "predicted slip at {:.2f} N: at {:.2f} N the part turned {:.5f} rad in the "
      "fingers; pushed on, the force peaked at {:.2f} N and it turned {:.3f} rad",
      predicted, 0.5 * predicted, turn_low, peak, turn_high);
  return run.Done(robot->TimeSeconds());
}

CheckResult CheckDeterminism(const Scenario& rod_on_pin, const PhysicsCheckOptions& options) {
  CheckRun run("determinism");
  CheckResult& r = run.r;
  double sim_time = 0.0;
  // Every step's axis readings and force readings, with all noise and errors on.
  auto trace = [&](std::uint64_t seed) {
    std::vector<double> out;
    SimulationOptions sim;
    sim.seed = seed;
    sim.world = options.world;
    sim.snapshot_every_steps = 1;
    sim.on_snapshot = [&](const WorldSnapshot& w) {
      for (double v : w.axis_readings) out.push_back(v);
      out.insert(out.end(), {w.reading.x, w.reading.y, w.reading.z, w.reading.r});
    };
    auto robot = MakeSimulatedLittleRobot(rod_on_pin, sim);
    const double detect = Param(robot->model(), "detect-contact");
    Stepping(&r, [&] {
      robot->Move(MoveAxis(Axis::kX, robot->ReadAxes()[I(Axis::kX)] - 0.1,
                           Test(ForceChannel::kX, ForceCondition::Op::kLess, -detect)));
      robot->Move(MoveAxis(Axis::kZ, robot->ReadAxes()[I(Axis::kZ)] + 0.02, std::nullopt));
    });
    sim_time += robot->TimeSeconds();
    return out;
  };
  const std::vector<double> a = trace(options.seed);
  const std::vector<double> b = trace(options.seed);
  const std::vector<double> c = trace(options.seed + 1);
  const bool same =
      a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
  long first_difference = -1;
  for (std::size_t i = 0; i < std::min(a.size(), c.size()); ++i) {
    if (a[i] != c[i]) {
      first_difference = static_cast<long>(i);
      break;
    }
  }
  const bool differs = a.size() != c.size() || first_difference >= 0;
  r.pass = same && differs;
  Figure(&r, "samples", static_cast<double>(a.size()));
  Figure(&r, "identical", same ? 1 : 0);
  Figure(&r, "other_seed_differs", differs ? 1 : 0);
  r.summary = fmt::format("seed {} twice: {} values {}; seed {}: {}", options.seed, a.size(),
                          same ? "bit-identical" : "DIFFERENT", options.seed + 1,
                          differs ? "differs" : "IDENTICAL");
  return run.Done(sim_time);
}

std::vector<CheckResult> RunPhysicsChecks(const Scenario& rod_on_pin,
                                          const PhysicsCheckOptions& options) {
  return {CheckTightFit(rod_on_pin, options),     CheckRimLanding(rod_on_pin, options),
          CheckTableTouch(rod_on_pin, options),   CheckOverforce(rod_on_pin, options),
          CheckForceReading(rod_on_pin, options), CheckNoise(rod_on_pin, options),
          CheckSlip(rod_on_pin, options),         CheckDeterminism(rod_on_pin, options)};
}

RealtimeMeasure MeasureRealtime(const Scenario& rod_on_pin, const PhysicsCheckOptions& options) {
  RealtimeMeasure out;
  SimulationOptions sim;
  sim.seed = options.seed;
  sim.world = options.world;
  sim.noise = false;
  auto robot = MakeSimulatedLittleRobot(rod_on_pin, sim);
  const Fit fit = FindFit(robot->scene());
  const double detect = Param(robot->model(), "detect-contact");
  const double push = Param(robot->model(), "inserting-force");
  auto phase = [&](const std::string& name, const MotionRequest& m) {
    RealtimePhase p;
    p.name = name;
    const long s0 = robot->steps();
    const double t0 = robot->TimeSeconds();
    const Clock::time_point w0 = Clock::now();
    const double c0 = CpuSeconds();
    robot->Move(m);
    p.wall_s = Seconds(w0);
    p.cpu_s = CpuSeconds() - c0;
    p.sim_s = robot->TimeSeconds() - t0;
    p.steps = robot->steps() - s0;
    out.sim_s += p.sim_s;
    out.wall_s += p.wall_s;
    out.cpu_s += p.cpu_s;
    out.steps += p.steps;
    out.phases.push_back(p);
  };
  auto at = [&](Axis a) { return robot->ReadAxes()[I(a)]; };
  const double x0 = at(Axis::kX);
  const double y0 = at(Axis::kY);
  const double z0 = at(Axis::kZ);
  phase("lift", MoveAxis(Axis::kZ, z0 + 0.3, std::nullopt));
  phase("lower", MoveAxis(Axis::kZ, z0, std::nullopt));
  phase("aside", MoveAxis(Axis::kY, y0 + 4 * fit.clearance, std::nullopt));
  phase("land",
        MoveAxis(Axis::kX, x0 - 0.2, Test(ForceChannel::kX, ForceCondition::Op::kLess, -detect)));
  phase("back", MoveAxis(Axis::kX, at(Axis::kX) + 0.02, std::nullopt));
  phase("align", MoveAxis(Axis::kY, y0, std::nullopt));
  MotionRequest insert =
      MoveAxis(Axis::kX, x0 - 0.5, Test(ForceChannel::kX, ForceCondition::Op::kLess, -push));
  insert.servos = {{Axis::kY, 0.0}, {Axis::kZ, 0.0}};
  phase("push-into", insert);
  return out;
}

double RealtimeFactor(const std::vector<CheckResult>& results) {
  double sim = 0.0;
  double wall = 0.0;
  for (const CheckResult& r : results) {
    sim += r.sim_s;
    wall += r.step_wall_s;
  }
  return wall > 0 ? sim / wall : 0.0;
}

}  // namespace lama
