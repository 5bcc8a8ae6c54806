#include "llama_runtime/checker.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "engine/common/error.h"
#include "engine/common/units.h"
#include "llama_runtime/axes.h"
#include "llama_runtime/builtins.h"
#include "llama_runtime/reff.h"

namespace lama::llama {

std::string Diagnostic::ToString() const { return where.ToString() + ": error: " + message; }

namespace {

using sexpr::Node;

// Thrown inside the compiler at the first problem in a top-level form (or a DEFUN's statement);
// the compiler records it and goes on with the next one.
struct CheckFailure {
  SourceLocation where;
  std::string message;
};

[[noreturn]] void Fail(const Node& at, std::string message) {
  throw CheckFailure{at.loc, std::move(message)};
}

constexpr std::string_view kSpecialForms[] = {
    "QUOTE", "SETQ",   "COND",    "IF",     "PROGN",  "AND",    "OR",     "LET",
    "PROG",  "GO",     "RETURN",  "DEFUN",  "CHANGE", "MOVE",   "SIMULT", "CONTACT?",
    "GETMF", "ERROR",  "ERROR?",  "REF",    "REFF",   "ATTACH", "INCH",   "INCHES",
    "MM",    "DEGREE", "DEGREES", "RADIAN", "RADIANS"};

bool IsSpecialForm(std::string_view name) {
  return std::find(std::begin(kSpecialForms), std::end(kSpecialForms), name) !=
         std::end(kSpecialForms);
}

std::optional<Reading> ReadingFromName(std::string_view n) {
  static const std::pair<std::string_view, Reading> kNames[] = {
      {"XPOS", Reading::kXPos},     {"YPOS", Reading::kYPos},     {"ZPOS", Reading::kZPos},
      {"RPOS", Reading::kRPos},     {"GPOS", Reading::kGPos},     {"VRPOS", Reading::kVRPos},
      {"VGPOS", Reading::kVGPos},   {"XFORCE", Reading::kXForce}, {"YFORCE", Reading::kYForce},
      {"ZFORCE", Reading::kZForce}, {"RFORCE", Reading::kRForce}};
  for (const auto& [name, r] : kNames) {
    if (n == name) return r;
  }
  return std::nullopt;
}

std::optional<ForceChannel> ChannelFromName(std::string_view n) {
  if (n == "XFORCE") return ForceChannel::kX;
  if (n == "YFORCE") return ForceChannel::kY;
  if (n == "ZFORCE") return ForceChannel::kZ;
  if (n == "RFORCE") return ForceChannel::kR;
  return std::nullopt;
}

// Names a program may not bind or assign.
bool IsConstantName(std::string_view n) {
  return n == "T" || n == "NIL" || n == "TABLE" || n == "ARM" || ReadingFromName(n).has_value();
}

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string Suggest(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = 3;
  for (const std::string& c : candidates) {
    const std::size_t d = EditDistance(name, c);
    if (d < best_d && d < std::max<std::size_t>(2, c.size() / 2)) {
      best_d = d;
      best = c;
    }
  }
  return best.empty() ? std::string() : " (did you mean " + best + "?)";
}

Value NodeToValue(const Node& n) {
  switch (n.kind) {
    case sexpr::Kind::kSymbol:
      if (n.text == "NIL") return Value::Nil();
      if (n.text == "T") return Value::True();
      return Value::Symbol(n.text);
    case sexpr::Kind::kNumber:
      return Value::Number(n.number);
    case sexpr::Kind::kString:
      return Value::String(n.text);
    case sexpr::Kind::kList: {
      std::vector<Value> items;
      items.reserve(n.items.size());
      for (const Node& i : n.items) items.push_back(NodeToValue(i));
      return Value::List(std::move(items));
    }
  }
  return Value::Nil();
}

Type TypeOf(const Value& v) {
  switch (v.kind) {
    case ValueKind::kNil:
    case ValueKind::kTrue:
      return Type::kBool;
    case ValueKind::kNumber:
      return Type::kNumber;
    case ValueKind::kString:
      return Type::kString;
    case ValueKind::kSymbol:
      return Type::kSymbol;
    case ValueKind::kList:
      return Type::kList;
    case ValueKind::kReff:
      return Type::kReff;
  }
  return Type::kAny;
}

Expr Constant(Value v, const Node& form) {
  Expr e;
  e.op = Op::kConst;
  e.type = TypeOf(v);
  e.constant = std::move(v);
  e.form = &form;
  return e;
}

std::string AxisList() { return "X Y Z RX RY RZ (or R) G VRX VRY VRZ VG"; }

std::string FormatAxisValue(Axis a, double v) {
  if (IsRotary(a)) return fmt::format("{:.6g} rad ({:.4g} deg)", v + 0.0, ToDegrees(v) + 0.0);
  return fmt::format("{:.6g} in", v + 0.0);
}

// A motion recorded for the static checks that need LOCAL-REF (done after the whole program is
// compiled, when every binding of LOCAL-REF is known).
struct PendingMotion {
  const Node* form = nullptr;
  const Node* axis_node = nullptr;
  Axis axis = Axis::kX;
  bool relative = true;
  std::optional<double> position;  // when constant
};

class Compiler {
 public:
  Compiler(Program& program, const RobotModel& robot, const ParameterTable& params)
      : prog_(program), robot_(robot), params_(params) {}

  std::vector<Diagnostic> Run();

 private:
  struct Scope {
    std::vector<std::pair<std::string, int>> vars;
  };
  struct ProgContext {
    std::map<std::string, int> tags;
  };
  struct Ctx {
    bool stmt = false;  // statement position of the innermost PROG: GO and RETURN allowed
  };
  struct FunctionDecl {
    int index = -1;
    std::vector<std::string> params;
    int local_ref_param = -1;
  };

  // --- passes
  void DeclareFunctions();
  void CompileDefun(const Node& form, int index);
  void CheckPendingMotions();
  void CheckGlobals();
  void Record(const CheckFailure& e) {
    if (errors_.size() < kMaxDiagnostics) errors_.push_back({e.where, e.message});
  }

  // --- expressions
  Expr Compile(const Node& n, Ctx ctx);
  Expr CompileSymbol(const Node& n);
  Expr CompileList(const Node& n, Ctx ctx);
  Expr CompileTyped(const Node& n, Type want, const std::string& what);
  Expr CompileNumber(const Node& n, const std::string& what) {
    return CompileTyped(n, Type::kNumber, what);
  }
  Expr CompileVectorOrValue(const Node& n, const std::string& what);
  std::vector<Expr> CompileBody(const Node& n, std::size_t first, Ctx ctx);

  Expr CompileSetq(const Node& n);
  Expr CompileCond(const Node& n, Ctx ctx);
  Expr CompileLet(const Node& n, Ctx ctx);
  Expr CompileProg(const Node& n);
  Expr CompileGo(const Node& n, Ctx ctx);
  Expr CompileMotion(const Node& n);
  Expr CompileSimult(const Node& n);
  Expr CompileContact(const Node& n);
  Expr CompileGetmf(const Node& n);
  Expr CompileErrorForm(const Node& n);
  Expr CompileRef(const Node& n);
  Expr CompileAttach(const Node& n);
  Expr CompileUnit(const Node& n);
  Expr CompileCall(const Node& n, const std::string& name);
  ForceTest CompileForce(const Node& n, std::vector<Expr>* args);
  void CheckWith(const Node& motion_form, const MotionSpec& spec);

  // --- scopes
  int Lookup(const std::string& name) const;
  int NewSlot() {
    ++slots_used_;
    frame_size_ = std::max(frame_size_, slots_used_);
    return slots_used_ - 1;
  }
  int GlobalIndex(const std::string& name);
  void NoteLocalRefBinding(const Expr& value);
  std::optional<RigidTransform> StaticPose(const Expr& e) const;

  Program& prog_;
  const RobotModel& robot_;
  const ParameterTable& params_;
  std::vector<Diagnostic> errors_;

  std::map<std::string, FunctionDecl> functions_;
  std::vector<Scope> scopes_;
  std::vector<ProgContext> progs_;
  int slots_used_ = 0;
  int frame_size_ = 0;

  std::map<std::string, int> global_index_;
  std::set<std::string> assigned_globals_;
  std::set<std::string> setq_names_;  // every SETQ target in the text, for error recovery
  std::vector<std::pair<std::string, const Node*>> global_refs_;

  // LOCAL-REF's static values: TABLE, then one per binding; unknown_local_ref_ when some binding
  // is not a constant (or ATTACH appears, which can move any reff).
  std::vector<std::pair<RigidTransform, const Node*>> local_ref_candidates_{
      {RigidTransform(), nullptr}};
  bool unknown_local_ref_ = false;
  std::vector<PendingMotion> pending_;
};

// ---------------------------------------------------------------------------------------------
// Passes

void CollectSetqNames(const Node& n, std::set<std::string>* out) {
  if (!n.IsList()) return;
  if (n.Head() == "SETQ") {
    for (std::size_t i = 1; i < n.size(); i += 2) {
      if (n[i].IsSymbol()) out->insert(n[i].text);
    }
  }
  for (const Node& c : n.items) CollectSetqNames(c, out);
}

bool MentionsAttach(const Node& n) {
  if (!n.IsList()) return false;
  if (n.Head() == "ATTACH") return true;
  for (const Node& c : n.items) {
    if (MentionsAttach(c)) return true;
  }
  return false;
}

std::vector<Diagnostic> Compiler::Run() {
  for (const Node& f : prog_.forms) {
    CollectSetqNames(f, &setq_names_);
    if (MentionsAttach(f)) unknown_local_ref_ = true;
  }
  DeclareFunctions();

  // Top-level forms in order; DEFUNs were declared first so that calls may precede them.
  prog_.toplevel.op = Op::kProgn;
  prog_.toplevel.form = prog_.forms.empty() ? nullptr : &prog_.forms.front();
  int defun_index = 0;
  for (const Node& f : prog_.forms) {
    if (f.Head() == "DEFUN") {
      CompileDefun(f, defun_index++);
      continue;
    }
    const std::size_t scopes = scopes_.size();
    try {
      prog_.toplevel.args.push_back(Compile(f, Ctx{}));
    } catch (const CheckFailure& e) {
      Record(e);
      scopes_.resize(scopes);
      progs_.clear();
    }
  }
  prog_.toplevel_frame_size = frame_size_;

  CheckPendingMotions();
  CheckGlobals();
  prog_.globals.resize(global_index_.size());
  for (const auto& [name, index] : global_index_) {
    prog_.globals[static_cast<std::size_t>(index)] = name;
  }
  std::stable_sort(errors_.begin(), errors_.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return std::tie(a.where.line, a.where.col) < std::tie(b.where.line, b.where.col);
  });
  return std::move(errors_);
}

void Compiler::DeclareFunctions() {
  for (const Node& f : prog_.forms) {
    if (f.Head() != "DEFUN") continue;
    try {
      if (f.size() < 3)
        Fail(f, "DEFUN needs a name, a parameter list and a body: (DEFUN NAME (ARGS...) FORMS...)");
      const Node& name = f[1];
      if (!name.IsSymbol()) Fail(name, "DEFUN's name must be a symbol, got " + name.ToString());
      if (IsSpecialForm(name.text) || FindBuiltin(name.text) != nullptr) {
        Fail(name, name.text + " is a LLAMA primitive and cannot be redefined");
      }
      if (IsConstantName(name.text)) Fail(name, name.text + " cannot be the name of a function");
      if (functions_.count(name.text)) Fail(name, "function " + name.text + " is defined twice");
      const Node& params = f[2];
      if (!params.IsList() && !params.IsSymbol("NIL")) {
        Fail(params, "DEFUN's parameter list must be a list of symbols, got " + params.ToString());
      }
      FunctionDecl decl;
      for (const Node& p : params.items) {
        if (!p.IsSymbol()) Fail(p, "a parameter must be a symbol, got " + p.ToString());
        if (IsConstantName(p.text)) Fail(p, p.text + " cannot be a parameter name");
        if (std::find(decl.params.begin(), decl.params.end(), p.text) != decl.params.end()) {
          Fail(p, "parameter " + p.text + " appears twice");
        }
        if (p.text == "LOCAL-REF") decl.local_ref_param = static_cast<int>(decl.params.size());
        decl.params.push_back(p.text);
      }
      decl.index = static_cast<int>(prog_.functions.size());
      Function fn;
      fn.name = name.text;
      fn.form = &f;
      prog_.functions.push_back(std::move(fn));
      functions_[name.text] = decl;
    } catch (const CheckFailure& e) {
      Record(e);
    }
  }
}

void Compiler::CompileDefun(const Node& f, int) {
  if (f.size() < 3 || !f[1].IsSymbol()) return;  // reported by DeclareFunctions
  auto it = functions_.find(f[1].text);
  if (it == functions_.end() ||
      prog_.functions[static_cast<std::size_t>(it->second.index)].form != &f) {
    return;  // a duplicate or invalid definition, already reported
  }
  const FunctionDecl& decl = it->second;
  Function& fn = prog_.functions[static_cast<std::size_t>(decl.index)];
  // Each function has its own frame.
  const int saved_used = slots_used_;
  const int saved_size = frame_size_;
  slots_used_ = 0;
  frame_size_ = 0;
  scopes_.push_back({});
  for (const std::string& p : decl.params) {
    if (p == "LOCAL-REF") {
      fn.param_slots.push_back(-1);
      continue;
    }
    const int slot = NewSlot();
    scopes_.back().vars.emplace_back(p, slot);
    fn.param_slots.push_back(slot);
  }
  fn.body.op = Op::kProgn;
  fn.body.form = &f;
  for (std::size_t i = 3; i < f.size(); ++i) {
    const std::size_t scopes = scopes_.size();
    try {
      fn.body.args.push_back(Compile(f[i], Ctx{}));
    } catch (const CheckFailure& e) {
      Record(e);
      scopes_.resize(scopes);
      progs_.clear();
    }
  }
  scopes_.pop_back();
  fn.frame_size = frame_size_;
  slots_used_ = saved_used;
  frame_size_ = saved_size;
}

void Compiler::CheckGlobals() {
  std::set<std::string> reported;
  for (const auto& [name, node] : global_refs_) {
    if (assigned_globals_.count(name)) continue;
    if (!errors_.empty() && setq_names_.count(name)) continue;  // its SETQ had an error
    if (!reported.insert(name).second) continue;
    std::vector<std::string> known(assigned_globals_.begin(), assigned_globals_.end());
    for (const char* c : {"T", "NIL", "TABLE", "ARM", "LOCAL-REF", "XPOS", "YPOS", "ZPOS", "RPOS",
                          "GPOS", "XFORCE", "YFORCE", "ZFORCE", "RFORCE"}) {
      known.emplace_back(c);
    }
    std::string hint = Suggest(name, known);
    if (hint.empty() && (functions_.count(name) || FindBuiltin(name) || IsSpecialForm(name))) {
      hint = " (" + name + " is a function: call it as (" + name + " ...))";
    }
    Record({node->loc, "unknown variable " + name +
                           ": it is not a parameter, not bound by LET or "
                           "PROG, and never assigned with SETQ" +
                           hint});
  }
}

int Compiler::GlobalIndex(const std::string& name) {
  auto it = global_index_.find(name);
  if (it != global_index_.end()) return it->second;
  const int index = static_cast<int>(global_index_.size());
  global_index_[name] = index;
  return index;
}

int Compiler::Lookup(const std::string& name) const {
  for (auto s = scopes_.rbegin(); s != scopes_.rend(); ++s) {
    for (auto v = s->vars.rbegin(); v != s->vars.rend(); ++v) {
      if (v->first == name) return v->second;
    }
  }
  return -1;
}

std::optional<RigidTransform> Compiler::StaticPose(const Expr& e) const {
  if (e.op == Op::kConst && e.constant.kind == ValueKind::kReff) {
    if (e.constant.reff == TableReff()) return RigidTransform();
    return std::nullopt;
  }
  if (e.op == Op::kRef && e.args.size() == 3 && e.args[0].op == Op::kConst &&
      e.args[1].op == Op::kConst) {
    const std::optional<RigidTransform> base = StaticPose(e.args[2]);
    if (!base) return std::nullopt;
    RigidTransform X;
    if (!RefTransform(e.args[0].constant, e.args[1].constant, e.index == 1, &X).empty()) {
      return std::nullopt;
    }
    return *base * X;
  }
  return std::nullopt;
}

void Compiler::NoteLocalRefBinding(const Expr& value) {
  if (std::optional<RigidTransform> X = StaticPose(value)) {
    local_ref_candidates_.emplace_back(*X, value.form);
  } else {
    unknown_local_ref_ = true;
  }
}

void Compiler::CheckPendingMotions() {
  std::vector<LocalFrame> frames;
  bool all_valid = true;
  for (const auto& [X, where] : local_ref_candidates_) {
    std::optional<LocalFrame> f = LocalFrame::From(X);
    if (!f) {
      const Eigen::Vector3d a = X.angles();
      Record({where->loc,
              fmt::format("LOCAL-REF can only be composed of translations and "
                          "rotations by multiples of pi/2 (Appendix 1); this reff is "
                          "rotated by ({:.6g} {:.6g} {:.6g}) deg in T",
                          ToDegrees(a.x()) + 0.0, ToDegrees(a.y()) + 0.0, ToDegrees(a.z()) + 0.0)});
      all_valid = false;
      continue;
    }
    frames.push_back(*f);
  }
  // Without every possible value of LOCAL-REF, only the interpreter can check the rest.
  if (unknown_local_ref_ || !all_valid) return;
  for (const PendingMotion& m : pending_) {
    try {
      if (IsHandRotation(m.axis) || IsViseRotation(m.axis)) {
        const bool hand = IsHandRotation(m.axis);
        const int wanted = hand ? 2 : 1;  // T's z for the hand, T's y for the vise
        bool possible = false;
        for (const LocalFrame& f : frames) {
          if (f.t_axis(LocalIndex(m.axis)) == wanted) possible = true;
        }
        if (!possible) {
          const LocalFrame& f = frames.front();
          const char* t_names = "xyz";
          const std::string about = std::string("T's ") + t_names[f.t_axis(LocalIndex(m.axis))];
          Fail(*m.axis_node, std::string("the Little Robot cannot rotate the ") +
                                 (hand ? "hand" : "vise") + " about " + about + " (" +
                                 std::string(ToString(m.axis)) + " in LOCAL-REF " + f.AxesString() +
                                 "): only rotations of the hand about its z axis and of the "
                                 "vise about the table's y axis exist (Appendix 1)");
        }
      }
      if (!m.position || frames.size() != 1) continue;
      const LocalFrame& f = frames.front();
      Axis robot_axis = m.axis;
      double target = *m.position;
      const int k = LocalIndex(m.axis);
      if (IsTranslation(m.axis)) {
        static constexpr Axis kT[3] = {Axis::kX, Axis::kY, Axis::kZ};
        robot_axis = kT[f.t_axis(k)];
        if (!m.relative) target = f.origin()[f.t_axis(k)] + f.t_sign(k) * target;
      } else if (IsHandRotation(m.axis) || IsViseRotation(m.axis)) {
        robot_axis = IsHandRotation(m.axis) ? Axis::kRZ : Axis::kVRY;
        if (!m.relative) target = f.t_sign(k) * (target - f.angle_offset(k));
      }
      if (!robot_.HasAxis(robot_axis)) continue;  // reported elsewhere
      const AxisSpec& s = robot_.axis(robot_axis);
      if (m.relative) {
        if (std::abs(target) > s.max - s.min + 1e-9) {
          Fail(*m.form, fmt::format("CHANGE {} BY {}: more than the whole travel of {} ({} to {})",
                                    ToString(m.axis), FormatAxisValue(robot_axis, target),
                                    ToString(robot_axis), FormatAxisValue(robot_axis, s.min),
                                    FormatAxisValue(robot_axis, s.max)));
        }
      } else if (target < s.min - 1e-9 || target > s.max + 1e-9) {
        Fail(*m.form,
             fmt::format("MOVE {} TO {}: the robot's {} would go to {}, outside its "
                         "travel [{}, {}]",
                         ToString(m.axis), FormatAxisValue(m.axis, *m.position),
                         ToString(robot_axis), FormatAxisValue(robot_axis, target),
                         FormatAxisValue(robot_axis, s.min), FormatAxisValue(robot_axis, s.max)));
      }
    } catch (const CheckFailure& e) {
      Record(e);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Expressions

Expr Compiler::Compile(const Node& n, Ctx ctx) {
  switch (n.kind) {
    case sexpr::Kind::kNumber:
      return Constant(Value::Number(n.number), n);
    case sexpr::Kind::kString: {
      // A string literal names a parameter (V.3.2's "detect-contact").
      const std::optional<double> v = params_.Find(n.text);
      if (!v) {
        Fail(n, "unknown parameter \"" + n.text + "\": the parameter table has " +
                    params_.NamesList() +
                    " (the robot file's parameters; add one with --param NAME=VALUE)");
      }
      Expr e = Constant(Value::Number(*v), n);
      return e;
    }
    case sexpr::Kind::kSymbol:
      return CompileSymbol(n);
    case sexpr::Kind::kList:
      return CompileList(n, ctx);
  }
  Fail(n, "unexpected form");
}

Expr Compiler::CompileSymbol(const Node& n) {
  const std::string& s = n.text;
  if (s == "NIL") return Constant(Value::Nil(), n);
  if (s == "T") return Constant(Value::True(), n);
  if (s == "TABLE") return Constant(Value::OfReff(TableReff()), n);
  if (s == "ARM") return Constant(Value::OfReff(ArmReff()), n);
  Expr e;
  e.form = &n;
  if (s == "LOCAL-REF") {
    e.op = Op::kLocalRef;
    e.type = Type::kAny;
    return e;
  }
  if (std::optional<Reading> r = ReadingFromName(s)) {
    e.op = Op::kReading;
    e.index = static_cast<int>(*r);
    e.type = Type::kNumber;
    return e;
  }
  const int slot = Lookup(s);
  if (slot >= 0) {
    e.op = Op::kLocal;
    e.index = slot;
    return e;
  }
  e.op = Op::kGlobal;
  e.index = GlobalIndex(s);
  global_refs_.emplace_back(s, &n);
  return e;
}

Expr Compiler::CompileTyped(const Node& n, Type want, const std::string& what) {
  Expr e = Compile(n, Ctx{});
  if (e.type != Type::kAny && e.type != want) {
    Fail(n, what + " must be " + ToString(want) + ", got " + ToString(e.type) +
                (e.op == Op::kConst ? " (" + e.constant.ToString() + ")" : ""));
  }
  return e;
}

// A list whose head is not a symbol, (0.5 0.0 0.5), is a literal vector of numeric expressions
// where a vector is expected (INCH, DEGREE, REF's lists).
Expr Compiler::CompileVectorOrValue(const Node& n, const std::string& what) {
  if (n.IsList() && !n.bracket && !n.items.empty() && !n[0].IsSymbol()) {
    Expr v;
    v.op = Op::kVector;
    v.type = Type::kList;
    v.form = &n;
    bool constant = true;
    for (const Node& item : n.items) {
      v.args.push_back(CompileNumber(item, "an element of " + what));
      constant = constant && v.args.back().op == Op::kConst;
    }
    if (constant) {
      std::vector<Value> items;
      for (const Expr& a : v.args) items.push_back(a.constant);
      return Constant(Value::List(std::move(items)), n);
    }
    return v;
  }
  return Compile(n, Ctx{});
}

std::vector<Expr> Compiler::CompileBody(const Node& n, std::size_t first, Ctx ctx) {
  std::vector<Expr> body;
  for (std::size_t i = first; i < n.size(); ++i) body.push_back(Compile(n[i], ctx));
  return body;
}

Expr Compiler::CompileList(const Node& n, Ctx ctx) {
  if (n.bracket) {
    Fail(n,
         "[...] is an object reference of the assembly description (scenario files); LLAMA "
         "programs name positions with reffs and axes");
  }
  if (n.items.empty()) return Constant(Value::Nil(), n);
  const Node& head = n[0];
  if (!head.IsSymbol()) {
    if (head.IsNumber() || head.IsString()) {
      Fail(n, n.ToString() +
                  " is not a function call: a list of numbers is only allowed inside "
                  "INCH, MM, DEGREE, RADIAN and REF (quote data with ')");
    }
    Fail(head, "a form must start with a function name, got " + head.ToString());
  }
  const std::string& h = head.text;
  Expr e;
  e.form = &n;
  if (h == "QUOTE") {
    if (n.size() != 2) Fail(n, "QUOTE takes one form");
    return Constant(NodeToValue(n[1]), n);
  }
  if (h == "SETQ") return CompileSetq(n);
  if (h == "COND") return CompileCond(n, ctx);
  if (h == "IF") {
    if (n.size() < 3 || n.size() > 4) Fail(n, "IF takes a test, a form and an optional else form");
    e.op = Op::kIf;
    e.args.push_back(Compile(n[1], Ctx{}));
    e.args.push_back(Compile(n[2], ctx));
    if (n.size() == 4) e.args.push_back(Compile(n[3], ctx));
    return e;
  }
  if (h == "PROGN") {
    e.op = Op::kProgn;
    e.args = CompileBody(n, 1, ctx);
    return e;
  }
  if (h == "AND" || h == "OR") {
    e.op = h == "AND" ? Op::kAnd : Op::kOr;
    e.args = CompileBody(n, 1, Ctx{});
    return e;
  }
  if (h == "LET") return CompileLet(n, ctx);
  if (h == "PROG") return CompileProg(n);
  if (h == "GO" || h == "RETURN") return CompileGo(n, ctx);
  if (h == "DEFUN") Fail(n, "DEFUN must be at the top level of the program");
  if (h == "CHANGE" || h == "MOVE") return CompileMotion(n);
  if (h == "SIMULT") return CompileSimult(n);
  if (h == "CONTACT?") return CompileContact(n);
  if (h == "GETMF") return CompileGetmf(n);
  if (h == "ERROR" || h == "ERROR?") return CompileErrorForm(n);
  if (h == "REF" || h == "REFF") return CompileRef(n);
  if (h == "ATTACH") return CompileAttach(n);
  if (h == "INCH" || h == "INCHES" || h == "MM" || h == "DEGREE" || h == "DEGREES" ||
      h == "RADIAN" || h == "RADIANS") {
    return CompileUnit(n);
  }
  if (h == "T") {
    Fail(n,
         "(T ...) is not a function call: a COND's default clause (T forms...) must be a clause "
         "of the COND itself - check the parentheses of the clause before it");
  }
  return CompileCall(n, h);
}

Expr Compiler::CompileSetq(const Node& n) {
  if (n.size() < 3 || n.size() % 2 == 0) {
    Fail(n, "SETQ takes pairs of a variable and a value: (SETQ VAR VALUE ...)");
  }
  Expr out;
  out.op = Op::kSetq;
  out.form = &n;
  for (std::size_t i = 1; i < n.size(); i += 2) {
    const Node& var = n[i];
    if (!var.IsSymbol()) Fail(var, "SETQ's target must be a variable name, got " + var.ToString());
    if (IsConstantName(var.text)) Fail(var, var.text + " is a constant and cannot be assigned");
    Expr value = Compile(n[i + 1], Ctx{});
    Expr set;
    set.form = &var;
    set.type = value.type;
    if (var.text == "LOCAL-REF") {
      NoteLocalRefBinding(value);
      set.op = Op::kSetLocalRef;
    } else if (const int slot = Lookup(var.text); slot >= 0) {
      set.op = Op::kSetLocal;
      set.index = slot;
    } else {
      set.op = Op::kSetGlobal;
      set.index = GlobalIndex(var.text);
      assigned_globals_.insert(var.text);
    }
    set.args.push_back(std::move(value));
    out.type = set.type;
    out.args.push_back(std::move(set));
  }
  return out;
}

Expr Compiler::CompileCond(const Node& n, Ctx ctx) {
  Expr e;
  e.op = Op::kCond;
  e.form = &n;
  for (std::size_t i = 1; i < n.size(); ++i) {
    const Node& clause = n[i];
    if (!clause.IsList() || clause.items.empty() || clause.bracket) {
      Fail(clause, "a COND clause must be a list (TEST FORMS...), got " + clause.ToString());
    }
    Expr c;
    c.op = Op::kClause;
    c.form = &clause;
    c.args.push_back(Compile(clause[0], Ctx{}));
    for (std::size_t j = 1; j < clause.size(); ++j) c.args.push_back(Compile(clause[j], ctx));
    e.args.push_back(std::move(c));
  }
  return e;
}

Expr Compiler::CompileLet(const Node& n, Ctx ctx) {
  if (n.size() < 2 || !(n[1].IsList() || n[1].IsSymbol("NIL")) || n[1].bracket) {
    Fail(n, "LET takes a list of bindings and a body: (LET ((VAR VALUE) ...) FORMS...)");
  }
  Expr e;
  e.op = Op::kLet;
  e.form = &n;
  std::vector<std::pair<std::string, const Node*>> names;
  for (const Node& b : n[1].items) {
    const Node* var = &b;
    const Node* value = nullptr;
    if (b.IsList() && !b.bracket) {
      if (b.items.empty() || b.size() > 2) {
        Fail(b, "a LET binding is VAR, (VAR) or (VAR VALUE), got " + b.ToString());
      }
      var = &b[0];
      if (b.size() == 2) value = &b[1];
    }
    if (!var->IsSymbol()) Fail(*var, "a LET variable must be a symbol, got " + var->ToString());
    if (IsConstantName(var->text)) Fail(*var, var->text + " is a constant and cannot be bound");
    for (const auto& [other, node] : names) {
      if (other == var->text) Fail(*var, "variable " + other + " is bound twice in this LET");
    }
    names.emplace_back(var->text, var);
    // Values are computed before any variable is bound (a parallel LET).
    Expr v = value ? Compile(*value, Ctx{}) : Constant(Value::Nil(), *var);
    if (var->text == "LOCAL-REF") NoteLocalRefBinding(v);
    e.args.push_back(std::move(v));
  }
  scopes_.push_back({});
  for (const auto& [name, node] : names) {
    if (name == "LOCAL-REF") {
      e.slots.push_back(-1);
      continue;
    }
    const int slot = NewSlot();
    scopes_.back().vars.emplace_back(name, slot);
    e.slots.push_back(slot);
  }
  for (std::size_t i = 2; i < n.size(); ++i) e.args.push_back(Compile(n[i], ctx));
  scopes_.pop_back();
  return e;
}

Expr Compiler::CompileProg(const Node& n) {
  if (n.size() < 2 || !(n[1].IsList() || n[1].IsSymbol("NIL")) || n[1].bracket) {
    Fail(n, "PROG takes a list of variables and a body: (PROG (VARS...) STATEMENTS-AND-TAGS...)");
  }
  Expr e;
  e.op = Op::kProg;
  e.form = &n;
  scopes_.push_back({});
  for (const Node& v : n[1].items) {
    if (!v.IsSymbol()) Fail(v, "a PROG variable must be a symbol, got " + v.ToString());
    if (IsConstantName(v.text) || v.text == "LOCAL-REF") {
      Fail(v, v.text + " cannot be a PROG variable");
    }
    for (const auto& [name, slot] : scopes_.back().vars) {
      if (name == v.text) Fail(v, "variable " + name + " appears twice in this PROG");
    }
    const int slot = NewSlot();
    scopes_.back().vars.emplace_back(v.text, slot);
    e.slots.push_back(slot);
  }
  // Tags first, so that GO can jump forward.
  ProgContext pc;
  int statement = 0;
  for (std::size_t i = 2; i < n.size(); ++i) {
    const Node& s = n[i];
    if (s.IsSymbol()) {
      if (s.text == "NIL" || s.text == "T") Fail(s, s.text + " cannot be a PROG tag");
      if (pc.tags.count(s.text)) Fail(s, "tag " + s.text + " appears twice in this PROG");
      pc.tags[s.text] = statement;
    } else if (s.IsList()) {
      ++statement;
    } else {
      Fail(s, "a PROG statement must be a form or a tag symbol, got " + s.ToString());
    }
  }
  progs_.push_back(std::move(pc));
  for (std::size_t i = 2; i < n.size(); ++i) {
    if (n[i].IsSymbol()) continue;
    e.args.push_back(Compile(n[i], Ctx{true}));
  }
  progs_.pop_back();
  scopes_.pop_back();
  return e;
}

Expr Compiler::CompileGo(const Node& n, Ctx ctx) {
  const std::string& h = n[0].text;
  if (progs_.empty() || !ctx.stmt) {
    Fail(n, h + " must be a statement of a PROG (or of a COND, IF, PROGN or LET that is one)");
  }
  Expr e;
  e.form = &n;
  if (h == "GO") {
    if (n.size() != 2 || !n[1].IsSymbol()) Fail(n, "GO takes one tag: (GO TAG)");
    auto it = progs_.back().tags.find(n[1].text);
    if (it == progs_.back().tags.end()) {
      Fail(n[1], "no tag " + n[1].text + " in the innermost PROG");
    }
    e.op = Op::kGo;
    e.index = it->second;
    return e;
  }
  if (n.size() > 2) Fail(n, "RETURN takes at most one value");
  e.op = Op::kReturn;
  if (n.size() == 2) e.args.push_back(Compile(n[1], Ctx{}));
  return e;
}

Expr Compiler::CompileCall(const Node& n, const std::string& name) {
  Expr e;
  e.form = &n;
  const int argc = static_cast<int>(n.size()) - 1;
  if (auto it = functions_.find(name); it != functions_.end()) {
    const FunctionDecl& d = it->second;
    if (argc != static_cast<int>(d.params.size())) {
      Fail(n, fmt::format("{} takes {} argument{}, got {}", name, d.params.size(),
                          d.params.size() == 1 ? "" : "s", argc));
    }
    e.op = Op::kCall;
    e.index = d.index;
    e.args = CompileBody(n, 1, Ctx{});
    if (d.local_ref_param >= 0) {
      NoteLocalRefBinding(e.args[static_cast<std::size_t>(d.local_ref_param)]);
    }
    return e;
  }
  const Builtin* b = FindBuiltin(name);
  if (b == nullptr) {
    std::vector<std::string> candidates;
    for (std::string_view s : kSpecialForms) candidates.emplace_back(s);
    for (std::string_view s : BuiltinNames()) candidates.emplace_back(s);
    for (const auto& [fname, d] : functions_) candidates.push_back(fname);
    std::string hint = Suggest(name, candidates);
    if (hint.empty() && (Lookup(name) >= 0 || assigned_globals_.count(name))) {
      hint = " (" + name + " is a variable)";
    }
    if (ChannelFromName(name) || ReadingFromName(name)) {
      hint =
          " (force tests are written (XFORCE < threshold) after WHILE or WITH; readings are "
          "(GETMF " +
          name + "))";
    }
    Fail(n[0], "unknown function " + name + hint);
  }
  if (argc < b->min_args || (b->max_args >= 0 && argc > b->max_args)) {
    std::string want = b->max_args < 0 ? fmt::format("at least {}", b->min_args)
                       : b->min_args == b->max_args
                           ? fmt::format("{}", b->min_args)
                           : fmt::format("{} to {}", b->min_args, b->max_args);
    Fail(n, fmt::format("{} takes {} argument{}, got {}", name, want,
                        (b->max_args == 1 && b->min_args == 1) ? "" : "s", argc));
  }
  e.op = Op::kBuiltin;
  e.index = BuiltinIndex(*b);
  e.type = b->result;
  bool constant = true;
  for (std::size_t i = 1; i < n.size(); ++i) {
    e.args.push_back(b->numeric_args ? CompileNumber(n[i], "an argument of " + name)
                                     : Compile(n[i], Ctx{}));
    constant = constant && e.args.back().op == Op::kConst;
  }
  if (constant) {
    std::vector<Value> values;
    for (const Expr& a : e.args) values.push_back(a.constant);
    try {
      return Constant(b->apply(values.data(), static_cast<int>(values.size())), n);
    } catch (const Fault& f) {
      Fail(n, f.what());
    }
  }
  return e;
}

Expr Compiler::CompileUnit(const Node& n) {
  const std::string& h = n[0].text;
  if (n.size() != 2) Fail(n, h + " takes one number or one list of numbers");
  double scale = 1.0;
  VectorUnit unit = VectorUnit::kLength;
  if (h == "MM") scale = 1.0 / kMmPerInch;
  if (h == "DEGREE" || h == "DEGREES") {
    scale = kPi / 180.0;
    unit = VectorUnit::kAngle;
  }
  if (h == "RADIAN" || h == "RADIANS") unit = VectorUnit::kAngle;
  Expr arg = CompileVectorOrValue(n[1], h);
  if (arg.type != Type::kAny && arg.type != Type::kNumber && arg.type != Type::kList) {
    Fail(n[1], h + " takes a number or a list of numbers, got " + ToString(arg.type));
  }
  Expr e;
  e.op = Op::kUnit;
  e.form = &n;
  e.index = static_cast<int>(unit);
  e.constant = Value::Number(scale);
  e.type = arg.type;
  if (arg.op == Op::kConst) {
    if (arg.constant.is_number()) return Constant(Value::Number(arg.constant.number * scale), n);
    std::vector<Value> items;
    for (const Value& v : arg.constant.items()) {
      if (!v.is_number()) Fail(n[1], h + " takes numbers, got " + v.ToString());
      items.push_back(Value::Number(v.number * scale));
    }
    return Constant(Value::List(std::move(items), unit), n);
  }
  e.args.push_back(std::move(arg));
  return e;
}

Expr Compiler::CompileRef(const Node& n) {
  if (n.size() != 4) {
    Fail(n, n[0].text +
                " takes a displacement list, an angle list and a base reff: (REF (INCH "
                "(x y z)) (DEGREE (a b c)) TABLE)");
  }
  Expr e;
  e.op = Op::kRef;
  e.form = &n;
  e.type = Type::kReff;
  e.index = n[0].text == "REFF" ? 1 : 0;
  for (int i = 1; i <= 2; ++i) {
    Expr v = CompileVectorOrValue(n[static_cast<std::size_t>(i)], n[0].text);
    if (v.type != Type::kAny && v.type != Type::kList) {
      Fail(n[static_cast<std::size_t>(i)],
           n[0].text + "'s displacements and angles are lists of three numbers, got " +
               ToString(v.type));
    }
    if (v.op == Op::kConst && v.constant.items().size() != 3) {
      Fail(n[static_cast<std::size_t>(i)],
           n[0].text + "'s displacements and angles are lists of three numbers, got " +
               v.constant.ToString());
    }
    e.args.push_back(std::move(v));
  }
  if (e.args[0].op == Op::kConst && e.args[1].op == Op::kConst) {
    RigidTransform X;
    std::string err = RefTransform(e.args[0].constant, e.args[1].constant, e.index == 1, &X);
    if (!err.empty()) Fail(n, err);
  }
  e.args.push_back(CompileTyped(n[3], Type::kReff, n[0].text + "'s base"));
  return e;
}

Expr Compiler::CompileAttach(const Node& n) {
  if (n.size() != 3) Fail(n, "ATTACH takes two reffs: (ATTACH REFF BASE)");
  if (n[1].IsSymbol("TABLE") || n[1].IsSymbol("ARM")) {
    Fail(n[1], "cannot ATTACH " + n[1].text + ": TABLE and ARM are fixed global reffs");
  }
  Expr e;
  e.op = Op::kAttach;
  e.form = &n;
  e.type = Type::kReff;
  e.args.push_back(CompileTyped(n[1], Type::kReff, "ATTACH's first argument"));
  e.args.push_back(CompileTyped(n[2], Type::kReff, "ATTACH's second argument"));
  return e;
}

Expr Compiler::CompileContact(const Node& n) {
  Expr e;
  e.op = Op::kContact;
  e.form = &n;
  e.type = Type::kBool;
  e.index = -1;
  if (n.size() == 1) return e;
  if (n.size() != 4) {
    Fail(n, "CONTACT? takes no arguments, or an axis and a range: (CONTACT? AXIS MIN MAX)");
  }
  if (!n[1].IsSymbol())
    Fail(n[1], "CONTACT?'s first argument is an axis name, got " + n[1].ToString());
  std::optional<Axis> a = AxisFromString(n[1].text);
  if (!a) Fail(n[1], "unknown axis " + n[1].text + "; the axes are " + AxisList());
  e.index = static_cast<int>(*a);
  e.args.push_back(CompileNumber(n[2], "CONTACT?'s minimum"));
  e.args.push_back(CompileNumber(n[3], "CONTACT?'s maximum"));
  return e;
}

Expr Compiler::CompileGetmf(const Node& n) {
  if (n.size() != 2) Fail(n, "GETMF takes one name: (GETMF ZPOS)");
  const Node* arg = &n[1];
  if (arg->Head() == "QUOTE" && arg->size() == 2) arg = &(*arg)[1];
  std::optional<Reading> r = arg->IsSymbol() ? ReadingFromName(arg->text) : std::nullopt;
  if (!r) {
    Fail(n[1],
         "GETMF reads XPOS YPOS ZPOS RPOS GPOS VRPOS VGPOS XFORCE YFORCE ZFORCE or RFORCE, "
         "got " +
             n[1].ToString());
  }
  Expr e;
  e.op = Op::kReading;
  e.form = &n;
  e.index = static_cast<int>(*r);
  e.type = Type::kNumber;
  return e;
}

Expr Compiler::CompileErrorForm(const Node& n) {
  Expr e;
  e.op = Op::kError;
  e.form = &n;
  for (std::size_t i = 1; i < n.size(); ++i) {
    if (n[i].IsString()) {
      e.args.push_back(Constant(Value::String(n[i].text), n[i]));
    } else {
      e.args.push_back(Compile(n[i], Ctx{}));
    }
  }
  return e;
}

ForceTest Compiler::CompileForce(const Node& n, std::vector<Expr>* args) {
  ForceTest t;
  t.form = &n;
  if (!n.IsList() || n.bracket || n.items.empty()) {
    Fail(n,
         "expected a force test such as (XFORCE < \"detect-contact\"), or AND, OR, NOT of "
         "tests, got " +
             n.ToString());
  }
  const std::string_view h = n.Head();
  if (h == "AND" || h == "OR" || h == "NOT") {
    t.kind = h == "AND"  ? ForceCondition::Kind::kAnd
             : h == "OR" ? ForceCondition::Kind::kOr
                         : ForceCondition::Kind::kNot;
    if (n.size() < 2) Fail(n, std::string(h) + " needs at least one force test");
    if (h == "NOT" && n.size() != 2) Fail(n, "NOT takes one force test");
    for (std::size_t i = 1; i < n.size(); ++i) t.children.push_back(CompileForce(n[i], args));
    return t;
  }
  if (n.size() == 3 && n[0].IsSymbol() && ChannelFromName(n[0].text)) {
    t.kind = ForceCondition::Kind::kTest;
    t.channel = *ChannelFromName(n[0].text);
    const Node& op = n[1];
    if (op.IsSymbol("<")) {
      t.op = ForceCondition::Op::kLess;
    } else if (op.IsSymbol(">")) {
      t.op = ForceCondition::Op::kGreater;
    } else if (op.IsSymbol("=")) {
      t.op = ForceCondition::Op::kEqual;
      const std::string_view tol =
          t.channel == ForceChannel::kR ? kTorqueToleranceName : kForceToleranceName;
      if (!params_.Find(tol)) {
        Fail(op, "'=' holds within the parameter \"" + std::string(tol) +
                     "\", which the parameter table does not have (add it to the robot file's "
                     "parameters, or give --param " +
                     std::string(tol) + "=VALUE)");
      }
    } else {
      Fail(op, "a force test compares with <, > or =, got " + op.ToString());
    }
    t.threshold = static_cast<int>(args->size());
    args->push_back(CompileNumber(n[2], "a force threshold"));
    return t;
  }
  if (n[0].IsSymbol() && (n[0].text == "<" || n[0].text == ">" || n[0].text == "=")) {
    Fail(n, "force tests are written infix, (XFORCE < threshold), as in Appendix 1");
  }
  if (n[0].IsSymbol() && !ChannelFromName(n[0].text) && n.size() == 3 &&
      (n[1].IsSymbol("<") || n[1].IsSymbol(">") || n[1].IsSymbol("="))) {
    Fail(n[0], "unknown force channel " + n[0].text +
                   ": the channels are XFORCE YFORCE ZFORCE "
                   "RFORCE");
  }
  Fail(n,
       "expected a force test such as (XFORCE < \"detect-contact\"), or AND, OR, NOT of tests, "
       "got " +
           n.ToString());
}

void Compiler::CheckWith(const Node& form, const MotionSpec& spec) {
  const std::optional<ForceChannel> own = OwnChannel(spec.axis);
  if (!own) {
    Fail(form[1], std::string("WITH makes a force-driven motion, and ") +
                      std::string(ToString(spec.axis)) +
                      " has no force channel: only X, Y, Z and the hand's rotation do");
  }
  std::vector<const ForceTest*> tests;
  FlattenAnd(spec.condition, &tests);
  bool has_goal = false;
  std::set<ForceChannel> servoed;
  for (const ForceTest* t : tests) {
    if (t->kind != ForceCondition::Kind::kTest) {
      Fail(*t->form,
           "WITH moves so as to make the condition true (Appendix 1), so it takes a test "
           "or an AND of tests; OR and NOT are only allowed with WHILE");
    }
    if (t->channel == *own) {
      has_goal = true;
      continue;
    }
    if (t->op != ForceCondition::Op::kEqual) {
      Fail(*t->form, std::string("under WITH, a test on another axis's force is a dependent "
                                 "motion (V.1.3) and must be '=': ") +
                         ToString(t->channel) + " cannot be servoed to '" +
                         (t->op == ForceCondition::Op::kLess ? "<" : ">") +
                         "'; use WHILE for a guard");
    }
    if (!servoed.insert(t->channel).second) {
      Fail(*t->form, std::string(ToString(t->channel)) + " is servoed twice in this WITH");
    }
  }
  if (!spec.has_position && !has_goal) {
    Fail(form, std::string("(") + form[0].text + " " + std::string(ToString(spec.axis)) +
                   " WITH ...) without a position needs a test on " + ToString(*own) +
                   ": it gives the direction and the end of the motion");
  }
}

Expr Compiler::CompileMotion(const Node& n) {
  const bool relative = n[0].text == "CHANGE";
  const char* keyword = relative ? "BY" : "TO";
  if (n.size() < 2) {
    Fail(n, std::string(relative ? "(CHANGE AXIS BY AMOUNT [WHILE|WITH FORCE-OPTION])"
                                 : "(MOVE AXIS TO POSITION [WHILE|WITH FORCE-OPTION])") +
                ": the axis is missing");
  }
  const Node& axis_node = n[1];
  if (!axis_node.IsSymbol()) Fail(axis_node, "expected an axis name, got " + axis_node.ToString());
  const std::optional<Axis> axis = AxisFromString(axis_node.text);
  if (!axis) Fail(axis_node, "unknown axis " + axis_node.text + "; the axes are " + AxisList());
  auto spec = std::make_shared<MotionSpec>();
  spec->relative = relative;
  spec->axis = *axis;
  // Axes that exist independently of LOCAL-REF.
  const Axis needs = *axis == Axis::kG       ? Axis::kG
                     : *axis == Axis::kVG    ? Axis::kVG
                     : IsViseRotation(*axis) ? Axis::kVRY
                     : IsHandRotation(*axis) ? Axis::kRZ
                                             : *axis;
  if (!robot_.HasAxis(needs)) {
    Fail(axis_node, "robot " + robot_.name + " has no axis " + std::string(ToString(needs)) +
                        (IsViseRotation(*axis) || *axis == Axis::kVG ? " (it has no vise)" : ""));
  }
  Expr e;
  e.op = Op::kMotion;
  e.form = &n;
  e.type = Type::kSymbol;
  std::size_t i = 2;
  if (i < n.size() && n[i].IsSymbol(keyword)) {
    if (i + 1 >= n.size()) Fail(n[i], std::string(keyword) + " must be followed by a number");
    e.args.push_back(CompileNumber(
        n[i + 1], std::string(relative ? "the amount of CHANGE" : "the position of MOVE")));
    spec->has_position = true;
    i += 2;
  } else if (i < n.size() && (n[i].IsSymbol("BY") || n[i].IsSymbol("TO"))) {
    Fail(n[i], relative ? "CHANGE takes BY (a relative amount); MOVE takes TO"
                        : "MOVE takes TO (an absolute position); CHANGE takes BY");
  }
  if (i < n.size()) {
    if (n[i].IsSymbol("WHILE")) {
      spec->mode = MotionSpec::Mode::kWhile;
    } else if (n[i].IsSymbol("WITH")) {
      spec->mode = MotionSpec::Mode::kWith;
    } else {
      Fail(n[i], std::string("expected ") +
                     (spec->has_position ? "" : keyword + std::string(", ")) +
                     "WHILE or WITH, got " + n[i].ToString());
    }
    if (i + 1 >= n.size()) Fail(n[i], n[i].text + " must be followed by a force option");
    spec->condition = CompileForce(n[i + 1], &e.args);
    if (i + 2 < n.size()) {
      Fail(n[i + 2], "unexpected " + n[i + 2].ToString() + " after the force option");
    }
  }
  if (!spec->has_position && spec->mode != MotionSpec::Mode::kWith) {
    Fail(n, std::string("(") + n[0].text + " " + axis_node.text + " ...) needs " + keyword +
                (relative ? " AMOUNT" : " POSITION") +
                (spec->mode == MotionSpec::Mode::kWhile
                     ? ": WHILE only stops a motion, it does not say where it goes"
                     : ""));
  }
  if (spec->mode == MotionSpec::Mode::kWith) CheckWith(n, *spec);
  PendingMotion pm;
  pm.form = &n;
  pm.axis_node = &axis_node;
  pm.axis = *axis;
  pm.relative = relative;
  if (spec->has_position && e.args[0].op == Op::kConst) pm.position = e.args[0].constant.number;
  pending_.push_back(pm);
  ++prog_.motion_statements;
  e.motion = std::move(spec);
  return e;
}

Expr Compiler::CompileSimult(const Node& n) {
  if (n.size() < 2) Fail(n, "SIMULT takes one or more motions: (SIMULT (CHANGE X BY 1) ...)");
  Expr e;
  e.op = Op::kSimult;
  e.form = &n;
  e.type = Type::kSymbol;
  std::set<Axis> axes;
  std::set<ForceChannel> servo_channels;
  for (std::size_t i = 1; i < n.size(); ++i) {
    const Node& m = n[i];
    if (m.Head() != "CHANGE" && m.Head() != "MOVE") {
      Fail(m, "SIMULT's parts must be single-axis motions (CHANGE or MOVE), got " + m.ToString());
    }
    Expr me = CompileMotion(m);
    if (!axes.insert(me.motion->axis).second) {
      Fail(m[1], "axis " + std::string(ToString(me.motion->axis)) + " moves twice in this SIMULT");
    }
    if (me.motion->mode == MotionSpec::Mode::kWith) {
      std::vector<const ForceTest*> tests;
      FlattenAnd(me.motion->condition, &tests);
      for (const ForceTest* t : tests) {
        if (t->channel != OwnChannel(me.motion->axis)) servo_channels.insert(t->channel);
      }
    }
    e.args.push_back(std::move(me));
  }
  for (const Expr& me : e.args) {
    const std::optional<ForceChannel> own = OwnChannel(me.motion->axis);
    if (own && servo_channels.count(*own)) {
      Fail(me.form->items[1], "axis " + std::string(ToString(me.motion->axis)) +
                                  " both moves and is servoed to a force in this SIMULT");
    }
  }
  return e;
}

}  // namespace

CheckResult Check(std::vector<sexpr::Node> forms, const std::string& file, const RobotModel& robot,
                  const ParameterTable& parameters) {
  CheckResult result;
  auto program = std::make_unique<Program>();
  program->file = file;
  program->forms = std::move(forms);
  Compiler compiler(*program, robot, parameters);
  result.errors = compiler.Run();
  if (result.errors.empty()) result.program = std::move(program);
  return result;
}

CheckResult ReadAndCheck(std::string_view text, const std::string& file, const RobotModel& robot,
                         const ParameterTable& parameters) {
  std::vector<sexpr::Node> forms;
  try {
    forms = sexpr::ReadAll(text, file);
  } catch (const InputError& e) {
    CheckResult r;
    r.errors.push_back({e.where(), e.message()});
    return r;
  }
  if (forms.empty()) {
    // An empty file, or one of comments only: almost surely the wrong file, and nothing to run.
    CheckResult r;
    r.errors.push_back({SourceLocation{file, 1, 1},
                        "the program has no forms (empty, or only comments): nothing to run"});
    return r;
  }
  return Check(std::move(forms), file, robot, parameters);
}

CheckResult ReadAndCheckFile(const std::string& path, const RobotModel& robot,
                             const ParameterTable& parameters) {
  const auto fail = [&](const std::string& message) {
    CheckResult r;
    r.errors.push_back({SourceLocation{path, 0, 0}, message});
    return r;
  };
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return fail("no such file");
  if (std::filesystem::is_directory(path, ec)) return fail("is a directory, expected a program");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > (16u << 20)) return fail("file is larger than 16 MiB; not a LLAMA program");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail("cannot open file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return ReadAndCheck(buffer.str(), path, robot, parameters);
}

}  // namespace lama::llama
