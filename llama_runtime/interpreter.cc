#include "llama_runtime/interpreter.h"

#include <fmt/format.h>

#include <algorithm>

#include "engine/common/error.h"
#include "engine/common/units.h"
#include "llama_runtime/builtins.h"
#include "llama_runtime/motion.h"
#include "llama_runtime/reff.h"

namespace lama::llama {

const char* ToString(RunResult::Status s) {
  switch (s) {
    case RunResult::Status::kFinished:
      return "finished";
    case RunResult::Status::kRaised:
      return "raised";
    case RunResult::Status::kFault:
      return "fault";
  }
  return "?";
}

namespace {

// (ERROR ...) unwinds the whole run.
struct Raised {
  std::string message;
  SourceLocation where;
};

struct LocatedFault {
  std::string message;
  SourceLocation where;
};

[[noreturn]] void FaultAt(const Expr& e, std::string message) {
  throw LocatedFault{std::move(message), e.loc()};
}

const Value& TerminationSymbol(Termination t) {
  static const Value kPosition = Value::Symbol("POSITION");
  static const Value kForce = Value::Symbol("FORCE");
  static const Value kTime = Value::Symbol("TIME");
  switch (t) {
    case Termination::kPosition:
      return kPosition;
    case Termination::kForce:
      return kForce;
    case Termination::kTime:
      return kTime;
  }
  return kPosition;
}

class Interpreter {
 public:
  Interpreter(const Program& program, Robot& robot, const ParameterTable& params, TraceSink* trace,
              const RunOptions& options)
      : prog_(program), robot_(robot), params_(params), trace_(trace), options_(options) {
    force_tolerance_ = params_.Find(kForceToleranceName).value_or(0.0);
    torque_tolerance_ = params_.Find(kTorqueToleranceName).value_or(0.0);
  }

  RunResult Run();

 private:
  enum class Control { kNormal, kGo, kReturn };

  Value Eval(const Expr& e);
  Control Exec(const Expr& e);
  Value EvalProg(const Expr& e);
  // Binds a LET's variables; true when it pushed a LOCAL-REF binding (the caller pops it).
  bool BindLet(const Expr& e);
  Value CallFunction(const Expr& e);
  Value DoMotion(const Expr& e);
  Value ReadValue(const Expr& e);
  bool Contact(const Expr& e);
  Value MakeRef(const Expr& e);
  Value DoAttach(const Expr& e);
  [[noreturn]] void RaiseError(const Expr& e);
  void Assign(const Expr& set, Value v);
  LocalFrame CurrentFrame(const Expr& e);
  double Number(const Expr& e, const char* what) {
    const Value v = Eval(e);
    if (!v.is_number()) {
      FaultAt(e, std::string(what) + " must be a number, got " + ToString(v.kind) + " (" +
                     v.ToString() + ")");
    }
    return v.number;
  }
  void Count(const Expr& e) {
    if (++statements_ > options_.max_statements) {
      FaultAt(e, fmt::format("the program ran more than {} statements (an endless loop?)",
                             options_.max_statements));
    }
  }

  const Program& prog_;
  Robot& robot_;
  const ParameterTable& params_;
  TraceSink* trace_;
  RunOptions options_;
  double force_tolerance_ = 0.0;
  double torque_tolerance_ = 0.0;

  std::vector<Value> stack_;
  std::size_t base_ = 0;
  std::vector<Value> globals_;
  std::vector<bool> global_set_;
  std::vector<Value> local_ref_;  // dynamic bindings; [0] is the global value
  int go_target_ = 0;
  Value return_value_;
  long long statements_ = 0;
  int depth_ = 0;
  int motions_ = 0;
  std::optional<MotionResult> last_;
};

RunResult Interpreter::Run() {
  RunResult result;
  stack_.assign(static_cast<std::size_t>(prog_.toplevel_frame_size), Value::Nil());
  globals_.assign(prog_.globals.size(), Value::Nil());
  global_set_.assign(prog_.globals.size(), false);
  local_ref_.assign(1, Value::OfReff(TableReff()));
  try {
    for (const Expr& form : prog_.toplevel.args) result.value = Eval(form);
    result.status = RunResult::Status::kFinished;
  } catch (const Raised& r) {
    result.status = RunResult::Status::kRaised;
    result.message = r.message;
    result.where = r.where;
  } catch (const LocatedFault& f) {
    result.status = RunResult::Status::kFault;
    result.message = f.message;
    result.where = f.where;
  }
  result.motions = motions_;
  result.statements = statements_;
  return result;
}

void Interpreter::Assign(const Expr& set, Value v) {
  switch (set.op) {
    case Op::kSetLocal:
      stack_[base_ + static_cast<std::size_t>(set.index)] = std::move(v);
      return;
    case Op::kSetGlobal:
      globals_[static_cast<std::size_t>(set.index)] = std::move(v);
      global_set_[static_cast<std::size_t>(set.index)] = true;
      return;
    case Op::kSetLocalRef:
      local_ref_.back() = std::move(v);
      return;
    default:
      throw InternalError("bad assignment node");
  }
}

Value Interpreter::Eval(const Expr& e) {
  switch (e.op) {
    case Op::kConst:
      return e.constant;
    case Op::kLocal:
      return stack_[base_ + static_cast<std::size_t>(e.index)];
    case Op::kGlobal: {
      const auto i = static_cast<std::size_t>(e.index);
      if (!global_set_[i]) {
        FaultAt(e, "variable " + prog_.globals[i] + " has no value yet (its SETQ has not run)");
      }
      return globals_[i];
    }
    case Op::kLocalRef:
      return local_ref_.back();
    case Op::kReading:
      return ReadValue(e);
    default:
      break;
  }
  Count(e);
  switch (e.op) {
    case Op::kSetq: {
      Value last;
      for (const Expr& set : e.args) {
        last = Eval(set.args[0]);
        Assign(set, last);
      }
      return last;
    }
    case Op::kBuiltin: {
      const Builtin& b = BuiltinAt(e.index);
      const std::size_t n = e.args.size();
      try {
        if (n <= 4) {
          Value buf[4];
          for (std::size_t i = 0; i < n; ++i) buf[i] = Eval(e.args[i]);
          return b.apply(buf, static_cast<int>(n));
        }
        std::vector<Value> buf;
        buf.reserve(n);
        for (const Expr& a : e.args) buf.push_back(Eval(a));
        return b.apply(buf.data(), static_cast<int>(n));
      } catch (const Fault& f) {
        FaultAt(e, f.what());
      }
    }
    case Op::kCall:
      return CallFunction(e);
    case Op::kVector: {
      std::vector<Value> items;
      items.reserve(e.args.size());
      for (const Expr& a : e.args) items.push_back(Value::Number(Number(a, "a list element")));
      return Value::List(std::move(items));
    }
    case Op::kUnit: {
      const Value v = Eval(e.args[0]);
      const double scale = e.constant.number;
      const auto unit = static_cast<VectorUnit>(e.index);
      if (v.is_number()) return Value::Number(v.number * scale);
      if (v.kind == ValueKind::kList) {
        std::vector<Value> items;
        for (const Value& x : v.items()) {
          if (!x.is_number()) FaultAt(e, "a unit form takes numbers, got " + v.ToString());
          items.push_back(Value::Number(x.number * scale));
        }
        return Value::List(std::move(items), unit);
      }
      FaultAt(e, std::string("a unit form takes a number or a list of numbers, got ") +
                     ToString(v.kind));
    }
    case Op::kCond:
      for (const Expr& clause : e.args) {
        Value test = Eval(clause.args[0]);
        if (!test.truthy()) continue;
        for (std::size_t i = 1; i < clause.args.size(); ++i) test = Eval(clause.args[i]);
        return test;
      }
      return Value::Nil();
    case Op::kIf:
      if (Eval(e.args[0]).truthy()) return Eval(e.args[1]);
      return e.args.size() > 2 ? Eval(e.args[2]) : Value::Nil();
    case Op::kProgn: {
      Value last;
      for (const Expr& a : e.args) last = Eval(a);
      return last;
    }
    case Op::kAnd: {
      Value last = Value::True();
      for (const Expr& a : e.args) {
        last = Eval(a);
        if (!last.truthy()) return last;
      }
      return last;
    }
    case Op::kOr:
      for (const Expr& a : e.args) {
        Value v = Eval(a);
        if (v.truthy()) return v;
      }
      return Value::Nil();
    case Op::kLet: {
      const bool binds_local_ref = BindLet(e);
      Value last;
      for (std::size_t i = e.slots.size(); i < e.args.size(); ++i) last = Eval(e.args[i]);
      if (binds_local_ref) local_ref_.pop_back();
      return last;
    }
    case Op::kProg:
      return EvalProg(e);
    case Op::kMotion:
    case Op::kSimult:
      return DoMotion(e);
    case Op::kContact:
      return Value::Bool(Contact(e));
    case Op::kError:
      RaiseError(e);
    case Op::kRef:
      return MakeRef(e);
    case Op::kAttach:
      return DoAttach(e);
    default:
      throw InternalError("LLAMA: unexpected node in expression position at " + e.loc().ToString());
  }
}

Interpreter::Control Interpreter::Exec(const Expr& e) {
  switch (e.op) {
    case Op::kGo:
      Count(e);
      go_target_ = e.index;
      return Control::kGo;
    case Op::kReturn:
      Count(e);
      return_value_ = e.args.empty() ? Value::Nil() : Eval(e.args[0]);
      return Control::kReturn;
    case Op::kCond:
      Count(e);
      for (const Expr& clause : e.args) {
        if (!Eval(clause.args[0]).truthy()) continue;
        for (std::size_t i = 1; i < clause.args.size(); ++i) {
          const Control c = Exec(clause.args[i]);
          if (c != Control::kNormal) return c;
        }
        return Control::kNormal;
      }
      return Control::kNormal;
    case Op::kIf:
      Count(e);
      if (Eval(e.args[0]).truthy()) return Exec(e.args[1]);
      return e.args.size() > 2 ? Exec(e.args[2]) : Control::kNormal;
    case Op::kProgn:
      Count(e);
      for (const Expr& a : e.args) {
        const Control c = Exec(a);
        if (c != Control::kNormal) return c;
      }
      return Control::kNormal;
    case Op::kLet: {
      Count(e);
      const bool binds_local_ref = BindLet(e);
      Control c = Control::kNormal;
      for (std::size_t i = e.slots.size(); i < e.args.size() && c == Control::kNormal; ++i) {
        c = Exec(e.args[i]);
      }
      if (binds_local_ref) local_ref_.pop_back();
      return c;
    }
    default:
      Eval(e);
      return Control::kNormal;
  }
}

bool Interpreter::BindLet(const Expr& e) {
  const std::size_t nb = e.slots.size();
  std::vector<Value> values;  // all computed before any is bound (a parallel LET)
  values.reserve(nb);
  for (std::size_t i = 0; i < nb; ++i) values.push_back(Eval(e.args[i]));
  bool binds_local_ref = false;
  for (std::size_t i = 0; i < nb; ++i) {
    if (e.slots[i] < 0) {
      local_ref_.push_back(std::move(values[i]));
      binds_local_ref = true;
    } else {
      stack_[base_ + static_cast<std::size_t>(e.slots[i])] = std::move(values[i]);
    }
  }
  return binds_local_ref;
}

Value Interpreter::EvalProg(const Expr& e) {
  for (int slot : e.slots) stack_[base_ + static_cast<std::size_t>(slot)] = Value::Nil();
  const std::size_t n = e.args.size();
  std::size_t pc = 0;
  while (pc < n) {
    switch (Exec(e.args[pc])) {
      case Control::kNormal:
        ++pc;
        break;
      case Control::kGo:
        pc = static_cast<std::size_t>(go_target_);
        break;
      case Control::kReturn:
        return std::move(return_value_);
    }
  }
  return Value::Nil();
}

Value Interpreter::CallFunction(const Expr& e) {
  const Function& fn = prog_.functions[static_cast<std::size_t>(e.index)];
  if (depth_ >= options_.max_call_depth) {
    FaultAt(e, fmt::format("calls nested more than {} deep (endless recursion in {}?)",
                           options_.max_call_depth, fn.name));
  }
  std::vector<Value> args;
  args.reserve(e.args.size());
  for (const Expr& a : e.args) args.push_back(Eval(a));
  const std::size_t saved_base = base_;
  const std::size_t new_base = stack_.size();
  stack_.resize(new_base + static_cast<std::size_t>(fn.frame_size));
  bool binds_local_ref = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const int slot = fn.param_slots[i];
    if (slot < 0) {
      local_ref_.push_back(std::move(args[i]));
      binds_local_ref = true;
    } else {
      stack_[new_base + static_cast<std::size_t>(slot)] = std::move(args[i]);
    }
  }
  base_ = new_base;
  ++depth_;
  Value result;
  for (const Expr& body : fn.body.args) result = Eval(body);
  --depth_;
  base_ = saved_base;
  stack_.resize(new_base);
  if (binds_local_ref) local_ref_.pop_back();
  return result;
}

LocalFrame Interpreter::CurrentFrame(const Expr& e) {
  const Value& v = local_ref_.back();
  if (v.kind != ValueKind::kReff || !v.reff) {
    FaultAt(e, "LOCAL-REF must be a reff, got " + v.ToString());
  }
  const RigidTransform X_TL = PoseInTable(*v.reff, HandPose(robot_.ReadAxes()));
  std::optional<LocalFrame> f = LocalFrame::From(X_TL);
  if (!f) {
    const Eigen::Vector3d a = X_TL.angles();
    FaultAt(e, fmt::format("LOCAL-REF ({}) can only be composed of translations and rotations by "
                           "multiples of pi/2 (Appendix 1); it is rotated by ({:.6g} {:.6g} "
                           "{:.6g}) deg in T",
                           v.reff->name, ToDegrees(a.x()) + 0.0, ToDegrees(a.y()) + 0.0,
                           ToDegrees(a.z()) + 0.0));
  }
  return *f;
}

Value Interpreter::ReadValue(const Expr& e) {
  const LocalFrame f = CurrentFrame(e);
  const auto r = static_cast<Reading>(e.index);
  try {
    switch (r) {
      case Reading::kXPos:
        return Value::Number(LocalPosition(Axis::kX, f, robot_.ReadAxes()));
      case Reading::kYPos:
        return Value::Number(LocalPosition(Axis::kY, f, robot_.ReadAxes()));
      case Reading::kZPos:
        return Value::Number(LocalPosition(Axis::kZ, f, robot_.ReadAxes()));
      case Reading::kRPos: {
        static constexpr Axis kRot[3] = {Axis::kRX, Axis::kRY, Axis::kRZ};
        return Value::Number(LocalPosition(kRot[f.local_of(2)], f, robot_.ReadAxes()));
      }
      case Reading::kVRPos: {
        static constexpr Axis kVRot[3] = {Axis::kVRX, Axis::kVRY, Axis::kVRZ};
        return Value::Number(LocalPosition(kVRot[f.local_of(1)], f, robot_.ReadAxes()));
      }
      case Reading::kGPos:
        return Value::Number(LocalPosition(Axis::kG, f, robot_.ReadAxes()));
      case Reading::kVGPos:
        return Value::Number(LocalPosition(Axis::kVG, f, robot_.ReadAxes()));
      case Reading::kXForce:
        return Value::Number(LocalForce(ForceChannel::kX, f, robot_.ReadForces()));
      case Reading::kYForce:
        return Value::Number(LocalForce(ForceChannel::kY, f, robot_.ReadForces()));
      case Reading::kZForce:
        return Value::Number(LocalForce(ForceChannel::kZ, f, robot_.ReadForces()));
      case Reading::kRForce:
        return Value::Number(LocalForce(ForceChannel::kR, f, robot_.ReadForces()));
    }
  } catch (const Fault& fault) {
    FaultAt(e, fault.what());
  }
  return Value::Nil();
}

bool Interpreter::Contact(const Expr& e) {
  if (!last_ || last_->termination == Termination::kPosition) return false;
  if (e.index < 0) return true;
  const double a = Number(e.args[0], "CONTACT?'s minimum");
  const double b = Number(e.args[1], "CONTACT?'s maximum");
  const LocalFrame f = CurrentFrame(e);
  double p = 0.0;
  try {
    p = LocalPosition(static_cast<Axis>(e.index), f, last_->end);
  } catch (const Fault& fault) {
    FaultAt(e, fault.what());
  }
  // "lies between min and max" (V.3.2), whichever is written first.
  return p >= std::min(a, b) && p <= std::max(a, b);
}

void Interpreter::RaiseError(const Expr& e) {
  std::string message;
  for (const Expr& a : e.args) {
    const Value v = Eval(a);
    if (!message.empty()) message += ' ';
    message += v.kind == ValueKind::kString ? v.str() : v.ToString();
  }
  throw Raised{std::move(message), e.loc()};
}

Value Interpreter::MakeRef(const Expr& e) {
  const Value first = Eval(e.args[0]);
  const Value second = Eval(e.args[1]);
  const Value base = Eval(e.args[2]);
  if (base.kind != ValueKind::kReff) {
    FaultAt(e.args[2], "the base of REF must be a reff, got " + base.ToString());
  }
  auto r = std::make_shared<Reff>();
  r->kind = Reff::Kind::kDefined;
  r->name = e.loc().ToString();
  r->base = base.reff;
  const std::string err = RefTransform(first, second, e.index == 1, &r->X_base_self);
  if (!err.empty()) FaultAt(e, err);
  return Value::OfReff(std::move(r));
}

Value Interpreter::DoAttach(const Expr& e) {
  const Value r = Eval(e.args[0]);
  const Value to = Eval(e.args[1]);
  if (r.kind != ValueKind::kReff) FaultAt(e.args[0], "ATTACH needs a reff, got " + r.ToString());
  if (to.kind != ValueKind::kReff) FaultAt(e.args[1], "ATTACH needs a reff, got " + to.ToString());
  const std::string err = Attach(*r.reff, to.reff, HandPose(robot_.ReadAxes()));
  if (!err.empty()) FaultAt(e, err);
  return r;
}

Value Interpreter::DoMotion(const Expr& e) {
  const bool simult = e.op == Op::kSimult;
  const std::size_t parts = simult ? e.args.size() : 1;
  std::vector<EvaluatedMotion> motions(parts);
  for (std::size_t p = 0; p < parts; ++p) {
    const Expr& m = simult ? e.args[p] : e;
    EvaluatedMotion& em = motions[p];
    em.spec = m.motion.get();
    em.thresholds.reserve(m.args.size());
    for (const Expr& a : m.args) {
      em.thresholds.push_back(Number(a, em.spec->has_position && em.thresholds.empty()
                                            ? "a motion's position"
                                            : "a force threshold"));
    }
    if (em.spec->has_position) em.position = em.thresholds[0];
  }
  MotionContext ctx;
  ctx.robot = &robot_.model();
  ctx.frame = CurrentFrame(e);
  ctx.start = robot_.ReadAxes();
  ctx.forces = robot_.ReadForces();
  ctx.force_tolerance = force_tolerance_;
  ctx.torque_tolerance = torque_tolerance_;
  MotionRequest request;
  try {
    request = ResolveMotions(motions, ctx);
  } catch (const Fault& f) {
    FaultAt(e, f.what());
  }
  request.source = e.loc();
  if (motions_ >= options_.max_motions) {
    FaultAt(e, fmt::format("the program made more than {} motions (a loop that makes no progress?)",
                           options_.max_motions));
  }
  MotionResult result;
  try {
    result = robot_.Move(request);
  } catch (const InputError& err) {
    FaultAt(e, "the robot refused the motion: " + err.message());
  }
  ++motions_;
  if (trace_ != nullptr) {
    MotionRecord rec;
    rec.index = motions_;
    rec.source = e.loc();
    rec.statement = e.form->ToString();
    rec.local_ref_axes = ctx.frame.AxesString();
    rec.local_ref_origin = ctx.frame.origin();
    rec.request = request;
    rec.result = result;
    if (const GroundTruth* gt = robot_.ground_truth()) {
      rec.has_ground_truth = true;
      rec.contacts = gt->LastMotionContacts();
      rec.part_poses = gt->PartPoses();
    }
    trace_->OnMotion(rec);
  }
  const Termination t = result.termination;
  last_ = std::move(result);
  return TerminationSymbol(t);
}

}  // namespace

RunResult RunProgram(const Program& program, Robot& robot, const ParameterTable& parameters,
                     TraceSink* trace, const RunOptions& options) {
  Interpreter interpreter(program, robot, parameters, trace, options);
  return interpreter.Run();
}

}  // namespace lama::llama
