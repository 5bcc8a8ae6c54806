// Reading the assembly operator file (docs/assembly.md).

#include "planner/assembly/operators.h"

#include <fmt/format.h>

#include <fstream>
#include <map>
#include <sstream>

#include "engine/common/error.h"
#include "llama_runtime/reader/sexpr.h"

namespace lama::assembly {
namespace {

// The vocabulary the planner interprets: name -> (roles, numbers). Roles -1: exactly the number
// given below; numbers likewise.
struct Arity {
  int roles = 0;
  int numbers = 0;
};
const std::map<std::string, Arity>& RequirementNames() {
  static const std::map<std::string, Arity> names = {
      {"HELD", {1, 0}},       {"CLAMPED", {1, 0}},   {"FREE", {1, 0}},
      {"GRASPABLE", {1, 0}},  {"CLAMPABLE", {1, 0}}, {"HAND-EMPTY", {0, 0}},
      {"VISE-EMPTY", {0, 0}}, {"SUPPORTED", {1, 0}}, {"IN-VISE", {1, 0}},
      {"ALIGNABLE", {2, 0}},  {"STURDY", {1, 0}},    {"PATH-THROUGH-OPENING", {2, 0}},
  };
  return names;
}
const std::map<std::string, Arity>& EffectNames() {
  static const std::map<std::string, Arity> names = {
      {"HELD", {1, 0}},      {"RELEASED", {1, 0}}, {"CLAMPED", {1, 0}},
      {"UNCLAMPED", {1, 0}}, {"FITS-IN", {2, 0}},
  };
  return names;
}
// What a description or plan may use and the planner must know.
const std::vector<std::string>& NeededOperators() {
  static const std::vector<std::string> ops = {
      "GRASP", "UNGRASP", "PLACE-IN-VISE", "REMOVE-FROM-VISE", "INSERT", "PUSH-INTO"};
  return ops;
}

std::string Keys(const std::map<std::string, Arity>& m) {
  std::string s;
  for (const auto& kv : m) s += (s.empty() ? "" : ", ") + kv.first;
  return s;
}

const sexpr::Node& ExpectList(const sexpr::Node& n, const std::string& what) {
  if (!n.IsList() || n.bracket || n.size() == 0 || !n[0].IsSymbol()) {
    throw InputError(n.loc, "expected " + what);
  }
  return n;
}

RoleRef ParseRole(const sexpr::Node& n, const OperatorSpec& op) {
  RoleRef r;
  const sexpr::Node* name = &n;
  if (n.IsList() && !n.bracket && n.size() == 2 && n[0].IsSymbol("ONE-OF")) {
    r.one_of = true;
    name = &n[1];
  }
  if (!name->IsSymbol()) {
    throw InputError(n.loc, "expected a role (one of the operator's ARGUMENTS, or (ONE-OF ROLE))");
  }
  r.role = name->text;
  bool known = false;
  std::string args;
  for (const std::string& a : op.arguments) {
    known = known || a == r.role;
    args += (args.empty() ? "" : " ") + a;
  }
  if (!known) {
    throw InputError(name->loc, fmt::format("{} is not an argument of {} (its ARGUMENTS are {})",
                                            name->spelling, op.name, args));
  }
  return r;
}

Condition ParseCondition(const sexpr::Node& n, const OperatorSpec& op,
                         const std::map<std::string, Arity>& vocabulary, const std::string& what) {
  ExpectList(n, what + " such as (HELD OBJ)");
  Condition c;
  c.name = n[0].text;
  c.loc = n.loc;
  auto it = vocabulary.find(c.name);
  if (it == vocabulary.end()) {
    throw InputError(
        n[0].loc, fmt::format("unknown {} {} (known: {})", what, n[0].spelling, Keys(vocabulary)));
  }
  for (std::size_t i = 1; i < n.size(); ++i) {
    const sexpr::Node& a = n[i];
    if (c.name == "FITS-IN" && a.IsList() && !a.bracket && a.size() == 2 && a[1].IsSymbol("AXIS") &&
        (a[0].IsSymbol("FREE-ALONG") || a[0].IsSymbol("FREE-ABOUT"))) {
      (a[0].IsSymbol("FREE-ALONG") ? c.free_along_axis : c.free_about_axis) = true;
      continue;
    }
    if (a.IsNumber()) {
      c.numbers.push_back(a.number);
      continue;
    }
    c.roles.push_back(ParseRole(a, op));
  }
  const Arity& want = it->second;
  if (static_cast<int>(c.roles.size()) != want.roles ||
      static_cast<int>(c.numbers.size()) != want.numbers) {
    throw InputError(n.loc,
                     fmt::format("{} takes {} role(s) and {} number(s), got {} and {}", c.name,
                                 want.roles, want.numbers, c.roles.size(), c.numbers.size()));
  }
  return c;
}

double NonNegativeNumber(const sexpr::Node& n, const std::string& what) {
  if (!n.IsNumber() || !(n.number >= 0)) {
    throw InputError(n.loc, "expected a non-negative number (" + what + ", inches)");
  }
  return n.number;
}

OperatorSpec ParseOperator(const sexpr::Node& form) {
  ExpectList(form, "(OPERATOR NAME (ARGUMENTS ...) ...)");
  if (!form[0].IsSymbol("OPERATOR")) {
    throw InputError(form[0].loc, "expected OPERATOR, got " + form[0].spelling);
  }
  if (form.size() < 2 || !form[1].IsSymbol()) {
    throw InputError(form.loc, "expected the operator's name after OPERATOR");
  }
  OperatorSpec op;
  op.name = form[1].text;
  op.loc = form.loc;
  bool have_arguments = false;
  for (std::size_t i = 2; i < form.size(); ++i) {
    const sexpr::Node& clause = ExpectList(
        form[i],
        "a clause: (ARGUMENTS ...), (ALIASES ...), (OPTION ...), (REQUIRES ...), (TOLERATES x), "
        "(CLEARANCE min max) or (ESTABLISHES ...)");
    const std::string head(clause.Head());
    if (head != "ARGUMENTS" && !have_arguments) {
      throw InputError(clause.loc, "(ARGUMENTS ...) must come first in " + op.name);
    }
    if (head == "ARGUMENTS") {
      for (std::size_t k = 1; k < clause.size(); ++k) {
        if (!clause[k].IsSymbol()) throw InputError(clause[k].loc, "expected an argument name");
        op.arguments.push_back(clause[k].text);
      }
      if (op.arguments.empty()) throw InputError(clause.loc, "an operator needs an argument");
      have_arguments = true;
    } else if (head == "ALIASES") {
      for (std::size_t k = 1; k < clause.size(); ++k) {
        if (!clause[k].IsSymbol()) throw InputError(clause[k].loc, "expected an operator name");
        op.aliases.push_back(clause[k].text);
      }
    } else if (head == "OPTION") {
      if (clause.size() < 2 || !clause[1].IsSymbol()) {
        throw InputError(clause.loc, "expected (OPTION NAME (HELD ROLE) (CLAMPED ROLE) ...)");
      }
      OperatorOption o;
      o.name = clause[1].text;
      o.loc = clause.loc;
      static const std::map<std::string, Arity> kOptionNames = {
          {"HELD", {1, 0}}, {"CLAMPED", {1, 0}}, {"FREE", {1, 0}}};
      for (std::size_t k = 2; k < clause.size(); ++k) {
        o.conditions.push_back(ParseCondition(clause[k], op, kOptionNames, "option condition"));
      }
      op.options.push_back(std::move(o));
    } else if (head == "REQUIRES") {
      for (std::size_t k = 1; k < clause.size(); ++k) {
        op.requires_.push_back(ParseCondition(clause[k], op, RequirementNames(), "requirement"));
      }
    } else if (head == "ESTABLISHES") {
      for (std::size_t k = 1; k < clause.size(); ++k) {
        op.establishes.push_back(ParseCondition(clause[k], op, EffectNames(), "effect"));
      }
    } else if (head == "TOLERATES") {
      if (clause.size() != 2) throw InputError(clause.loc, "expected (TOLERATES inches)");
      op.tolerates = NonNegativeNumber(clause[1], "the lateral uncertainty tolerated");
    } else if (head == "CLEARANCE") {
      if (clause.size() != 3) throw InputError(clause.loc, "expected (CLEARANCE min max)");
      const double lo = NonNegativeNumber(clause[1], "the smallest radial clearance");
      const double hi = NonNegativeNumber(clause[2], "the largest radial clearance");
      if (hi < lo) throw InputError(clause[2].loc, "CLEARANCE max is below min");
      op.clearance = std::make_pair(lo, hi);
    } else {
      throw InputError(clause[0].loc,
                       "unknown clause " + clause[0].spelling + " in OPERATOR " + op.name);
    }
  }
  if (!have_arguments) throw InputError(form.loc, "OPERATOR " + op.name + " has no ARGUMENTS");
  return op;
}

}  // namespace

std::string RoleRef::ToString() const { return one_of ? "(ONE-OF " + role + ")" : role; }

std::string Condition::ToString() const {
  std::string s = "(" + name;
  for (const RoleRef& r : roles) s += " " + r.ToString();
  for (double x : numbers) s += fmt::format(" {:g}", x);
  if (free_along_axis) s += " (FREE-ALONG AXIS)";
  if (free_about_axis) s += " (FREE-ABOUT AXIS)";
  return s + ")";
}

bool OperatorSpec::Names(const std::string& upper_name) const {
  if (name == upper_name) return true;
  for (const std::string& a : aliases)
    if (a == upper_name) return true;
  return false;
}

const OperatorSpec* OperatorLibrary::Find(const std::string& upper_name) const {
  for (const OperatorSpec& op : operators)
    if (op.Names(upper_name)) return &op;
  return nullptr;
}

const OperatorSpec& OperatorLibrary::Get(const std::string& upper_name) const {
  const OperatorSpec* op = Find(upper_name);
  if (op == nullptr) throw InternalError("operator " + upper_name + " missing from " + file);
  return *op;
}

OperatorLibrary ParseOperators(const std::string& text, const std::string& file) {
  OperatorLibrary lib;
  lib.file = file;
  for (const sexpr::Node& form : sexpr::ReadAll(text, file)) {
    OperatorSpec op = ParseOperator(form);
    for (const std::string& n : [&] {
           std::vector<std::string> all = op.aliases;
           all.push_back(op.name);
           return all;
         }()) {
      if (const OperatorSpec* before = lib.Find(n)) {
        throw InputError(form.loc, fmt::format("operator {} is defined twice (also at {})", n,
                                               before->loc.ToString()));
      }
    }
    lib.operators.push_back(std::move(op));
  }
  for (const std::string& needed : NeededOperators()) {
    if (const OperatorSpec* op = lib.Find(needed)) {
      // The planner binds a setup operator to one part and a fit to a peg and its holes.
      const std::size_t want = needed == "INSERT" || needed == "PUSH-INTO" ? 2 : 1;
      if (op->arguments.size() != want) {
        throw InputError(op->loc, fmt::format("{} must take {} argument(s), not {}", op->name, want,
                                              op->arguments.size()));
      }
    } else {
      throw InputError(SourceLocation{file, 0, 0},
                       "the operator file does not define " + needed + ", which the planner needs");
    }
  }
  return lib;
}

OperatorLibrary LoadOperators(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(SourceLocation{path, 0, 0}, "cannot read the operator file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseOperators(text.str(), path);
}

}  // namespace lama::assembly
