#include "planner/feedback/strategy.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "engine/common/error.h"
#include "engine/model/loader.h"

namespace lama {
namespace {

using sexpr::Node;

const std::set<std::string>& ArgTypes() {
  static const std::set<std::string> types = {"CYL", "CYL-HOLE", "CUBOID", "CUBOID-HOLE", "PART"};
  return types;
}

// Symbols a strategy may use inside constraints and expressions besides its arguments and
// variables.
const std::set<std::string>& KnownSymbols() {
  static const std::set<std::string> symbols = {
      "REFERENCE", "TOP",  "BOTTOM", "FRONT", "BACK",   "LEFT",   "RIGHT",  "SIDE",
      "CENTER",    "X",    "Y",      "Z",     "R",      "UP",     "DOWN",   "XPOS",
      "YPOS",      "ZPOS", "RPOS",   "GPOS",  "XFORCE", "YFORCE", "ZFORCE", "RFORCE",
      "HAND",      "VISE", "TABLE",  "T",     "NIL",    "=",      "<",      ">"};
  return symbols;
}

const std::set<std::string>& ExpressionHeads() {
  static const std::set<std::string> heads = {
      "+",  "-",      "*",       "/",      "+$",      "-$",    "*$",  "//$", "INCH", "INCHES",
      "MM", "DEGREE", "DEGREES", "RADIAN", "RADIANS", "GETMF", "ABS", "MIN", "MAX"};
  return heads;
}

[[noreturn]] void Fail(const Node& at, const std::string& message) {
  throw InputError(at.loc, message);
}

// Checks the symbols of an expression, constraint or force option.
void CheckForm(const Node& form, const Strategy& s, const std::set<std::string>& variables,
               bool constraint) {
  if (form.IsSymbol()) {
    const std::string& n = form.text;
    if (s.ArgIndex(n) >= 0 || variables.count(n) != 0 || KnownSymbols().count(n) != 0) return;
    Fail(form, "unknown name " + n + " in strategy " + s.name +
                   " (not an argument, a variable set by SETQ, a feature or an axis)");
  }
  if (!form.IsList()) return;
  if (form.size() == 0) Fail(form, "empty list in strategy " + s.name);
  const Node& head = form[0];
  if (head.IsSymbol()) {
    const std::string& h = head.text;
    // (ARG FEATURE): a feature of an argument.
    if (s.ArgIndex(h) >= 0 || h == "REFERENCE") {
      for (std::size_t i = 1; i < form.size(); ++i) CheckForm(form[i], s, variables, constraint);
      return;
    }
    // Infix force or quantity test: (ZFORCE = 0.), (CLEARANCE < 0.01).
    if (form.size() == 3 && form[1].IsSymbol() &&
        (form[1].text == "<" || form[1].text == ">" || form[1].text == "=")) {
      CheckForm(form[2], s, variables, false);
      return;
    }
    const bool known = IsConstraintName(h) || ExpressionHeads().count(h) != 0;
    if (!known) {
      Fail(head, "unknown " + std::string(constraint ? "constraint" : "function") + " " + h +
                     " in strategy " + s.name);
    }
    for (std::size_t i = 1; i < form.size(); ++i) CheckForm(form[i], s, variables, constraint);
    return;
  }
  for (const Node& item : form.items) CheckForm(item, s, variables, constraint);
}

MotionSpec ParseMotion(const Node& body, const Strategy& s) {
  MotionSpec m;
  m.loc = body.loc;
  const std::string_view verb = body.Head();
  m.verb = verb == "MOVE" ? MotionVerb::kMove : MotionVerb::kChange;
  if (body.size() < 2 || !body[1].IsSymbol()) {
    Fail(body, std::string(verb) + " needs an axis: (" + std::string(verb) + " X ...)");
  }
  std::optional<Axis> axis = AxisFromString(body[1].text);
  const std::set<Axis> allowed = {Axis::kX, Axis::kY,  Axis::kZ,  Axis::kRZ,
                                  Axis::kG, Axis::kVG, Axis::kVRY};
  if (!axis || allowed.count(*axis) == 0) {
    Fail(body[1], "unknown axis " + body[1].text + " in strategy " + s.name +
                      " (strategies move X, Y, Z, R of the reference frame, and G, VG, VRY)");
  }
  m.axis = *axis;
  std::size_t i = 2;
  const char* amount_word = m.verb == MotionVerb::kMove ? "TO" : "BY";
  if (i < body.size() && body[i].IsSymbol(amount_word)) {
    if (i + 1 >= body.size()) Fail(body[i], std::string(amount_word) + " needs a value");
    m.amount = body[i + 1];
    i += 2;
  }
  if (i < body.size() && (body[i].IsSymbol("WHILE") || body[i].IsSymbol("WITH"))) {
    m.guard = body[i].IsSymbol("WHILE") ? ForceGuard::kWhile : ForceGuard::kWith;
    if (i + 1 >= body.size()) Fail(body[i], body[i].text + " needs a force option");
    m.force = body[i + 1];
    i += 2;
  }
  if (i < body.size()) {
    Fail(body[i], "unexpected " + body[i].ToString() + " in " + std::string(verb) + " (expected " +
                      amount_word + " amount, then WHILE or WITH and a force option)");
  }
  return m;
}

}  // namespace

int Strategy::ArgIndex(const std::string& upper_name) const {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i].name == upper_name) return static_cast<int>(i);
  }
  return -1;
}

std::string ExpandedStep::Label() const {
  std::string out;
  for (const std::string& p : path) out += (out.empty() ? "" : "/") + p;
  return out;
}

Strategy ParseStrategy(const Node& form) {
  if (form.Head() != "STRATEGY") Fail(form, "expected (STRATEGY NAME (ARGS ...) ...)");
  if (form.size() < 3 || !form[1].IsSymbol() || !form[2].IsList() || form[2].bracket) {
    Fail(form, "expected (STRATEGY NAME (ARGS ...) clauses and steps ...)");
  }
  Strategy s;
  s.name = form[1].text;
  s.loc = form.loc;
  for (const Node& a : form[2].items) {
    if (!a.IsSymbol()) Fail(a, "strategy arguments must be names");
    if (s.ArgIndex(a.text) >= 0) Fail(a, "argument " + a.text + " is listed twice");
    s.args.push_back({a.text, "PART"});
  }
  std::set<std::string> variables;
  std::set<std::string> step_names;
  bool seen_type = false, seen_ref = false, seen_pre = false, seen_init = false;
  for (std::size_t i = 3; i < form.size(); ++i) {
    const Node& c = form[i];
    if (c.IsString() && i == 3) {
      s.doc = c.text;
      continue;
    }
    if (!c.IsList() || c.size() == 0 || !c[0].IsSymbol()) {
      Fail(c,
           "expected a clause (TYPE ...), (REFERENCE ...), (PRE-REQS ...), (INITIAL ...) or a "
           "step (NAME : BODY [SUCH-THAT constraint])");
    }
    const std::string& head = c[0].text;
    auto once = [&](bool* seen) {
      if (*seen) Fail(c, head + " is given twice in strategy " + s.name);
      *seen = true;
    };
    if (head == "DOC") {
      if (c.size() != 2 || !c[1].IsString()) Fail(c, "expected (DOC \"text\")");
      s.doc = c[1].text;
    } else if (head == "TYPE") {
      once(&seen_type);
      for (std::size_t k = 1; k < c.size(); ++k) {
        const Node& t = c[k];
        if (!t.IsList() || t.size() != 2 || !t[0].IsSymbol() || !t[1].IsSymbol()) {
          Fail(t, "expected (ARGUMENT TYPE), e.g. (PEG CYL)");
        }
        const int idx = s.ArgIndex(t[0].text);
        if (idx < 0) Fail(t[0], t[0].text + " is not an argument of " + s.name);
        if (ArgTypes().count(t[1].text) == 0) {
          Fail(t[1], "unknown type " + t[1].text +
                         " (expected CYL, CYL-HOLE, CUBOID, CUBOID-HOLE or PART)");
        }
        s.args[static_cast<std::size_t>(idx)].type = t[1].text;
      }
    } else if (head == "REFERENCE") {
      once(&seen_ref);
      if (c.size() != 2) Fail(c, "expected (REFERENCE constraint)");
      CheckForm(c[1], s, variables, true);
      s.reference = c[1];
    } else if (head == "PRE-REQS") {
      once(&seen_pre);
      for (std::size_t k = 1; k < c.size(); ++k) {
        CheckForm(c[k], s, variables, true);
        s.prereqs.push_back(c[k]);
      }
    } else if (head == "INITIAL") {
      once(&seen_init);
      if (c.size() != 2) Fail(c, "expected (INITIAL constraint)");
      CheckForm(c[1], s, variables, true);
      s.initial = c[1];
    } else {
      // A step: (NAME : BODY [SUCH-THAT constraint])
      if (c.size() < 3 || !c[1].IsSymbol(":")) {
        Fail(c, "expected a step (" + head +
                    " : BODY [SUCH-THAT constraint]) or a clause "
                    "TYPE, REFERENCE, PRE-REQS, INITIAL, DOC");
      }
      StrategyStep step;
      step.name = head;
      step.loc = c.loc;
      if (!step_names.insert(head).second)
        Fail(c[0], "step " + head + " is given twice in " + s.name);
      const Node& body = c[2];
      if (!body.IsList() || body.size() == 0 || !body[0].IsSymbol()) {
        Fail(body, "expected a motion, SETQ or strategy call as the body of step " + head);
      }
      const std::string& verb = body[0].text;
      if (verb == "CHANGE" || verb == "MOVE") {
        step.kind = StrategyStep::Kind::kMotion;
        step.motions.push_back(ParseMotion(body, s));
      } else if (verb == "SIMULT") {
        step.kind = StrategyStep::Kind::kSimult;
        if (body.size() < 3) Fail(body, "SIMULT needs two or more motions");
        for (std::size_t k = 1; k < body.size(); ++k) {
          const std::string_view h = body[k].Head();
          if (h != "CHANGE" && h != "MOVE") Fail(body[k], "SIMULT takes CHANGE and MOVE motions");
          step.motions.push_back(ParseMotion(body[k], s));
        }
      } else if (verb == "SETQ") {
        step.kind = StrategyStep::Kind::kSetq;
        if (body.size() != 3 || !body[1].IsSymbol())
          Fail(body, "expected (SETQ VARIABLE expression)");
        CheckForm(body[2], s, variables, false);
        step.variable = body[1].text;
        step.value = body[2];
        variables.insert(step.variable);
      } else {
        step.kind = StrategyStep::Kind::kCall;
        step.callee = verb;
        for (std::size_t k = 1; k < body.size(); ++k) {
          CheckForm(body[k], s, variables, false);
          step.call_args.push_back(body[k]);
        }
      }
      for (const MotionSpec& m : step.motions) {
        if (m.amount) CheckForm(*m.amount, s, variables, false);
        if (m.force) CheckForm(*m.force, s, variables, false);
      }
      std::size_t k = 3;
      if (k < c.size()) {
        if (!c[k].IsSymbol("SUCH-THAT") && !c[k].IsSymbol("SUCH-THAT:")) {
          Fail(c[k], "expected SUCH-THAT after the body of step " + head);
        }
        if (k + 1 >= c.size()) Fail(c[k], "SUCH-THAT needs a constraint");
        CheckForm(c[k + 1], s, variables, true);
        step.such_that = c[k + 1];
        k += 2;
      }
      if (k < c.size()) Fail(c[k], "unexpected " + c[k].ToString() + " after step " + head);
      s.steps.push_back(std::move(step));
    }
  }
  if (s.steps.empty()) Fail(form, "strategy " + s.name + " has no steps");
  return s;
}

void StrategyLibrary::AddText(const std::string& text, const std::string& name) {
  for (const Node& form : sexpr::ReadAll(text, name)) {
    Strategy s = ParseStrategy(form);
    auto it = strategies_.find(s.name);
    if (it != strategies_.end()) {
      Fail(form[1],
           "strategy " + s.name + " is defined twice (also at " + it->second.loc.ToString() + ")");
    }
    strategies_.emplace(s.name, std::move(s));
  }
}

void StrategyLibrary::AddFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(SourceLocation{path, 0, 0}, "cannot read strategy file");
  std::ostringstream text;
  text << in.rdbuf();
  AddText(text.str(), path);
}

StrategyLibrary StrategyLibrary::LoadDirectory(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError(SourceLocation{dir, 0, 0}, "strategy library is not a directory");
  }
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".lisp") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    throw InputError(SourceLocation{dir, 0, 0},
                     "the strategy library holds no .lisp file (scenarios/strategies/ is the "
                     "shipped one)");
  }
  StrategyLibrary lib;
  for (const std::string& f : files) lib.AddFile(f);
  lib.Validate();
  return lib;
}

void StrategyLibrary::Validate() const {
  // Calls resolve with the right arity, and no strategy calls itself, directly or not.
  std::map<std::string, int> state;  // 1 visiting, 2 done
  std::function<void(const Strategy&)> visit = [&](const Strategy& s) {
    state[s.name] = 1;
    for (const StrategyStep& step : s.steps) {
      if (step.kind != StrategyStep::Kind::kCall) continue;
      const Strategy* callee = Find(step.callee);
      if (callee == nullptr) {
        throw InputError(step.loc, "step " + step.name + " calls " + step.callee +
                                       ", which is neither a motion (CHANGE, MOVE, SIMULT, SETQ) "
                                       "nor a strategy of the library");
      }
      if (callee->args.size() != step.call_args.size()) {
        throw InputError(step.loc, step.callee + " takes " + std::to_string(callee->args.size()) +
                                       " arguments, given " +
                                       std::to_string(step.call_args.size()));
      }
      if (state[callee->name] == 1) {
        throw InputError(step.loc, "recursive strategy call: " + s.name + " calls " + callee->name +
                                       ", which leads back to " + s.name +
                                       " (calls are macro expansions, V.1.3)");
      }
      if (state[callee->name] == 0) visit(*callee);
    }
    state[s.name] = 2;
  };
  for (const auto& [name, s] : strategies_) {
    if (state[name] == 0) visit(s);
  }
}

const Strategy* StrategyLibrary::Find(const std::string& upper_name) const {
  auto it = strategies_.find(upper_name);
  return it == strategies_.end() ? nullptr : &it->second;
}

std::vector<std::string> StrategyLibrary::Names() const {
  std::vector<std::string> out;
  for (const auto& [name, s] : strategies_) out.push_back(name);
  return out;
}

namespace {

// Replaces argument symbols of `form` by their bindings.
Node Substitute(const Node& form, const std::map<std::string, Node>& bindings) {
  if (form.IsSymbol()) {
    auto it = bindings.find(form.text);
    return it == bindings.end() ? form : it->second;
  }
  if (!form.IsList()) return form;
  Node out = form;
  for (Node& item : out.items) item = Substitute(item, bindings);
  return out;
}

void ExpandInto(const StrategyLibrary& lib, const Strategy& s,
                const std::map<std::string, Node>& bindings, std::vector<std::string> path,
                std::vector<ExpandedStep>* out) {
  path.push_back(s.name);
  for (const StrategyStep& step : s.steps) {
    std::vector<std::string> step_path = path;
    step_path.push_back(step.name);
    if (step.kind == StrategyStep::Kind::kCall) {
      const Strategy* callee = lib.Find(step.callee);
      LAMA_CHECK(callee != nullptr);
      std::map<std::string, Node> inner;
      for (std::size_t i = 0; i < callee->args.size(); ++i) {
        inner.emplace(callee->args[i].name, Substitute(step.call_args[i], bindings));
      }
      ExpandInto(lib, *callee, inner, step_path, out);
      continue;
    }
    ExpandedStep e;
    e.strategy = &s;
    e.step = &step;
    e.path = step_path;
    e.bindings = bindings;
    out->push_back(std::move(e));
  }
}

}  // namespace

std::vector<ExpandedStep> StrategyLibrary::Expand(const std::string& name,
                                                  const std::vector<Node>& args) const {
  const Strategy* s = Find(name);
  if (s == nullptr) throw InputError({}, "unknown strategy " + name);
  if (args.size() != s->args.size()) {
    throw InputError(s->loc, name + " takes " + std::to_string(s->args.size()) +
                                 " arguments, given " + std::to_string(args.size()));
  }
  std::map<std::string, Node> bindings;
  for (std::size_t i = 0; i < args.size(); ++i) bindings.emplace(s->args[i].name, args[i]);
  std::vector<ExpandedStep> out;
  ExpandInto(*this, *s, bindings, {}, &out);
  return out;
}

}  // namespace lama
