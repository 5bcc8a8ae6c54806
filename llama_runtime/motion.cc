#include "llama_runtime/motion.h"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "engine/common/units.h"
#include "llama_runtime/axes.h"

namespace lama::llama {
namespace {

constexpr Axis kTranslation[3] = {Axis::kX, Axis::kY, Axis::kZ};
constexpr ForceChannel kChannel[3] = {ForceChannel::kX, ForceChannel::kY, ForceChannel::kZ};
constexpr const char* kTName[3] = {"x", "y", "z"};

std::size_t At(Axis a) { return static_cast<std::size_t>(a); }

// The T channel and sign of a local channel: F_local = sign * F_T[channel].
std::pair<ForceChannel, int> MapChannel(ForceChannel local, const LocalFrame& f) {
  if (local == ForceChannel::kR) return {ForceChannel::kR, f.t_sign(f.local_of(2))};
  const int k = static_cast<int>(local);
  return {kChannel[f.t_axis(k)], f.t_sign(k)};
}

ForceCondition Test(ForceChannel ch, ForceCondition::Op op, double threshold) {
  ForceCondition c;
  c.kind = ForceCondition::Kind::kTest;
  c.channel = ch;
  c.op = op;
  c.threshold = threshold;
  return c;
}

// (local op v) on T's channels. `=` becomes the band (v - tol, v + tol).
ForceCondition MapTest(ForceChannel local, ForceCondition::Op op, double v, double tol,
                       const LocalFrame& f) {
  const auto [ch, s] = MapChannel(local, f);
  using Op = ForceCondition::Op;
  if (op == Op::kEqual) {
    ForceCondition band;
    band.kind = ForceCondition::Kind::kAnd;
    band.children.push_back(Test(ch, Op::kGreater, s * v - tol));
    band.children.push_back(Test(ch, Op::kLess, s * v + tol));
    return band;
  }
  if (s > 0) return Test(ch, op, v);
  return Test(ch, op == Op::kLess ? Op::kGreater : Op::kLess, -v);
}

ForceCondition MapCondition(const ForceTest& t, const EvaluatedMotion& m, const MotionContext& c) {
  if (t.kind == ForceCondition::Kind::kTest) {
    const double tol = t.channel == ForceChannel::kR ? c.torque_tolerance : c.force_tolerance;
    return MapTest(t.channel, t.op, m.thresholds[static_cast<std::size_t>(t.threshold)], tol,
                   c.frame);
  }
  ForceCondition out;
  out.kind = t.kind;
  for (const ForceTest& child : t.children) out.children.push_back(MapCondition(child, m, c));
  return out;
}

ForceCondition Not(ForceCondition c) {
  ForceCondition n;
  n.kind = ForceCondition::Kind::kNot;
  n.children.push_back(std::move(c));
  return n;
}

std::string AxisValueText(Axis a, double v) {
  if (IsRotary(a)) return fmt::format("{:.6g} rad ({:.4g} deg)", v + 0.0, ToDegrees(v) + 0.0);
  return fmt::format("{:.6g} in", v + 0.0);
}

// The robot target of one motion, and the sign from local to robot direction.
struct Target {
  Axis axis = Axis::kX;
  double value = 0.0;
  int sign = 1;
};

Target ComputeTarget(const EvaluatedMotion& m, const MotionContext& c, double local_direction) {
  const MotionSpec& spec = *m.spec;
  const LocalFrame& f = c.frame;
  Target t;
  t.axis = RobotAxisOf(spec.axis, f);
  const int k = LocalIndex(spec.axis);
  const bool framed = spec.axis != Axis::kG && spec.axis != Axis::kVG;
  t.sign = framed ? f.t_sign(k) : 1;
  const AxisSpec& as = c.robot->axis(t.axis);
  if (!m.position) {
    // WITH without a position: the end of the travel in the goal's direction.
    const double dir = t.sign * local_direction;
    t.value = dir > 0 ? as.max : dir < 0 ? as.min : c.start[At(t.axis)];
    return t;
  }
  const double a = *m.position;
  if (spec.relative) {
    t.value = c.start[At(t.axis)] + t.sign * a;
  } else if (spec.axis == Axis::kX || spec.axis == Axis::kY || spec.axis == Axis::kZ) {
    t.value = f.origin()[f.t_axis(k)] + t.sign * a;
  } else if (framed) {
    t.value = t.sign * (a - f.angle_offset(k));
  } else {
    t.value = a;
  }
  return t;
}

}  // namespace

Axis RobotAxisOf(Axis local, const LocalFrame& f) {
  if (local == Axis::kG || local == Axis::kVG) return local;
  const int k = LocalIndex(local);
  const int j = f.t_axis(k);
  if (local == Axis::kX || local == Axis::kY || local == Axis::kZ) return kTranslation[j];
  if (IsHandRotation(local)) {
    if (j != 2) {
      throw Fault(
          fmt::format("the Little Robot cannot rotate the hand about T's {} ({} in "
                      "LOCAL-REF {}): only rotations of the hand about its z axis and of "
                      "the vise about the table's y axis exist (Appendix 1)",
                      kTName[j], ToString(local), f.AxesString()));
    }
    return Axis::kRZ;
  }
  if (j != 1) {
    throw Fault(
        fmt::format("the Little Robot cannot rotate the vise about T's {} ({} in "
                    "LOCAL-REF {}): the vise turns about the table's y axis only "
                    "(Appendix 1)",
                    kTName[j], ToString(local), f.AxesString()));
  }
  return Axis::kVRY;
}

double LocalPosition(Axis local, const LocalFrame& f, const AxisValues& axes) {
  const Axis robot = RobotAxisOf(local, f);
  const double q = axes[At(robot)];
  if (local == Axis::kG || local == Axis::kVG) return q;
  const int k = LocalIndex(local);
  if (local == Axis::kX || local == Axis::kY || local == Axis::kZ) {
    return f.t_sign(k) * (q - f.origin()[f.t_axis(k)]);
  }
  return f.angle_offset(k) + f.t_sign(k) * q;
}

double LocalForce(ForceChannel local, const LocalFrame& f, const ForceReading& reading) {
  const auto [ch, s] = MapChannel(local, f);
  return s * reading.Get(ch);
}

MotionRequest ResolveMotions(const std::vector<EvaluatedMotion>& motions, const MotionContext& c) {
  MotionRequest req;
  std::vector<ForceCondition> stops;
  std::set<Axis> driven;
  for (const EvaluatedMotion& m : motions) {
    const MotionSpec& spec = *m.spec;
    const std::optional<ForceChannel> own = OwnChannel(spec.axis);
    std::vector<ForceCondition> goals;
    double local_direction = 0.0;
    if (spec.mode == MotionSpec::Mode::kWith) {
      std::vector<const ForceTest*> tests;
      FlattenAnd(spec.condition, &tests);
      for (const ForceTest* t : tests) {
        const double v = m.thresholds[static_cast<std::size_t>(t->threshold)];
        const double tol = t->channel == ForceChannel::kR ? c.torque_tolerance : c.force_tolerance;
        if (own && t->channel == *own) {
          using FOp = ForceCondition::Op;
          FOp op = t->op;
          double threshold = v;
          const double now = LocalForce(t->channel, c.frame, c.forces);
          if (op == FOp::kEqual) {
            // Reached from the side the force starts on.
            if (now < v - tol) {
              op = FOp::kGreater;
              threshold = v - tol;
            } else if (now > v + tol) {
              op = FOp::kLess;
              threshold = v + tol;
            } else {
              op = FOp::kGreater;
              threshold = now - tol;  // already there: true at once
            }
          }
          if (local_direction == 0.0) {
            local_direction = op == FOp::kGreater ? (now > threshold ? 0.0 : 1.0)
                                                  : (now < threshold ? 0.0 : -1.0);
          }
          goals.push_back(MapTest(t->channel, op, threshold, tol, c.frame));
        } else {
          ForceServo servo;
          const auto [ch, s] = MapChannel(t->channel, c.frame);
          servo.axis = ch == ForceChannel::kR ? Axis::kRZ : kTranslation[static_cast<int>(ch)];
          servo.force = s * v;
          if (!c.robot->HasAxis(servo.axis)) {
            throw Fault("robot " + c.robot->name + " has no axis " +
                        std::string(ToString(servo.axis)) + " to servo " + ToString(t->channel));
          }
          if (!driven.insert(servo.axis).second) {
            throw Fault("robot axis " + std::string(ToString(servo.axis)) +
                        " would both move and be servoed (or be servoed twice)");
          }
          req.servos.push_back(servo);
        }
      }
    } else if (spec.mode == MotionSpec::Mode::kWhile) {
      stops.push_back(Not(MapCondition(spec.condition, m, c)));
    }
    const Target t = ComputeTarget(m, c, local_direction);
    if (!c.robot->HasAxis(t.axis)) {
      throw Fault("robot " + c.robot->name + " has no axis " + std::string(ToString(t.axis)));
    }
    const AxisSpec& as = c.robot->axis(t.axis);
    if (!std::isfinite(t.value) || t.value < as.min - 1e-9 || t.value > as.max + 1e-9) {
      throw Fault(fmt::format(
          "{} {} {} {}: the robot's {} would go to {}, outside its travel "
          "[{}, {}]",
          spec.relative ? "CHANGE" : "MOVE", ToString(spec.axis), spec.relative ? "BY" : "TO",
          m.position ? AxisValueText(spec.axis, *m.position) : "(limit)", ToString(t.axis),
          AxisValueText(t.axis, t.value), AxisValueText(t.axis, as.min),
          AxisValueText(t.axis, as.max)));
    }
    if (!driven.insert(t.axis).second) {
      throw Fault("robot axis " + std::string(ToString(t.axis)) +
                  " is driven twice in one motion (SIMULT parts must move different axes)");
    }
    req.goals.push_back({t.axis, std::clamp(t.value, as.min, as.max)});
    if (goals.size() == 1) {
      stops.push_back(std::move(goals.front()));
    } else if (goals.size() > 1) {
      ForceCondition all;
      all.kind = ForceCondition::Kind::kAnd;
      all.children = std::move(goals);
      stops.push_back(std::move(all));
    }
  }
  if (stops.size() == 1) {
    req.stop_when = std::move(stops.front());
  } else if (stops.size() > 1) {
    ForceCondition any;
    any.kind = ForceCondition::Kind::kOr;
    any.children = std::move(stops);
    req.stop_when = std::move(any);
  }
  return req;
}

}  // namespace lama::llama
