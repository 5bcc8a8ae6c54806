#include "robots/robot.h"

#include <cmath>

#include "engine/common/error.h"

namespace lama {

const char* ToString(Termination t) {
  switch (t) {
    case Termination::kPosition:
      return "POSITION";
    case Termination::kForce:
      return "FORCE";
    case Termination::kTime:
      return "TIME";
  }
  return "?";
}

const char* ToString(ForceChannel c) {
  switch (c) {
    case ForceChannel::kX:
      return "XFORCE";
    case ForceChannel::kY:
      return "YFORCE";
    case ForceChannel::kZ:
      return "ZFORCE";
    case ForceChannel::kR:
      return "RFORCE";
  }
  return "?";
}

double ForceReading::Get(ForceChannel c) const {
  switch (c) {
    case ForceChannel::kX:
      return x;
    case ForceChannel::kY:
      return y;
    case ForceChannel::kZ:
      return z;
    case ForceChannel::kR:
      return r;
  }
  return 0.0;
}

bool ForceCondition::Evaluate(const ForceReading& f, double equal_tolerance) const {
  return Evaluate(f, equal_tolerance, equal_tolerance);
}

bool ForceCondition::Evaluate(const ForceReading& f, double force_tolerance,
                              double torque_tolerance) const {
  switch (kind) {
    case Kind::kTest: {
      const double v = f.Get(channel);
      const double tol = channel == ForceChannel::kR ? torque_tolerance : force_tolerance;
      switch (op) {
        case Op::kLess:
          return v < threshold;
        case Op::kGreater:
          return v > threshold;
        case Op::kEqual:
          return std::abs(v - threshold) <= tol;
      }
      return false;
    }
    case Kind::kAnd:
      for (const ForceCondition& c : children) {
        if (!c.Evaluate(f, force_tolerance, torque_tolerance)) return false;
      }
      return true;
    case Kind::kOr:
      for (const ForceCondition& c : children) {
        if (c.Evaluate(f, force_tolerance, torque_tolerance)) return true;
      }
      return false;
    case Kind::kNot:
      LAMA_CHECK(children.size() == 1);
      return !children[0].Evaluate(f, force_tolerance, torque_tolerance);
  }
  return false;
}

std::string ForceCondition::ToString() const {
  switch (kind) {
    case Kind::kTest: {
      const char* op_text = op == Op::kLess ? "<" : op == Op::kGreater ? ">" : "=";
      return std::string("(") + lama::ToString(channel) + " " + op_text + " " +
             std::to_string(threshold) + ")";
    }
    case Kind::kAnd:
    case Kind::kOr: {
      std::string out = kind == Kind::kAnd ? "(AND" : "(OR";
      for (const ForceCondition& c : children) out += " " + c.ToString();
      return out + ")";
    }
    case Kind::kNot:
      return "(NOT " + (children.empty() ? std::string() : children[0].ToString()) + ")";
  }
  return "?";
}

}  // namespace lama
