#pragma once
// The assembly operators as data (thesis I.3 items (1)-(5)): what the Assembly Planner knows of
// GRASP, UNGRASP, PLACE-IN-VISE, REMOVE-FROM-VISE, INSERT and PUSH-INTO. Read from an
// S-expression file (scenarios/operators/assembly_operators.lisp, format in docs/assembly.md):
//
//   (OPERATOR INSERT
//     (ARGUMENTS OBJ1 OBJ2)
//     (OPTION HOLD-HOLE (HELD OBJ2) (CLAMPED OBJ1) (FREE OBJ2))   ; options, tried in order
//     (REQUIRES (ALIGNABLE OBJ1 OBJ2))                            ; every option
//     (TOLERATES 0.1) (CLEARANCE 0.0001 0.02)                     ; inches
//     (ESTABLISHES (FITS-IN OBJ1 OBJ2 (FREE-ALONG AXIS) (FREE-ABOUT AXIS))))
//
// The planner interprets a fixed vocabulary of conditions (kConditionNames below); a file that
// uses anything else, names a role that is not an argument or leaves out an operator the planner
// needs is refused with lama::InputError at the offending file:line:col.

#include <optional>
#include <string>
#include <vector>

#include "engine/common/source_location.h"

namespace lama::assembly {

// A role in a condition: an argument (OBJ, OBJ1, OBJ2), or (ONE-OF OBJ2): any one part it names.
struct RoleRef {
  std::string role;
  bool one_of = false;
  std::string ToString() const;  // "OBJ2" or "(ONE-OF OBJ2)"
};

// One condition, requirement or effect: (HELD OBJ), (CLEARANCE 0.0001 0.02), (FITS-IN OBJ1 OBJ2
// (FREE-ALONG AXIS)).
struct Condition {
  std::string name;  // upper-cased
  std::vector<RoleRef> roles;
  std::vector<double> numbers;
  bool free_along_axis = false;  // FITS-IN only
  bool free_about_axis = false;  // FITS-IN only
  SourceLocation loc;
  std::string ToString() const;
};

struct OperatorOption {
  std::string name;
  std::vector<Condition> conditions;  // HELD, CLAMPED, FREE
  SourceLocation loc;
};

struct OperatorSpec {
  std::string name;  // upper-cased, e.g. PUSH-INTO
  std::vector<std::string> aliases;
  std::vector<std::string> arguments;
  std::vector<OperatorOption> options;  // empty: the operator has one way only
  std::vector<Condition> requires_;     // every option
  std::vector<Condition> establishes;
  std::optional<double> tolerates;                     // lateral uncertainty bound (in)
  std::optional<std::pair<double, double>> clearance;  // radial clearance min, max (in)
  SourceLocation loc;

  bool Names(const std::string& upper_name) const;
};

class OperatorLibrary {
 public:
  std::string file;
  std::vector<OperatorSpec> operators;

  // The operator named `upper_name` (or an alias), or nullptr.
  const OperatorSpec* Find(const std::string& upper_name) const;
  // The same, or an InternalError naming the file (the loader checked that it is there).
  const OperatorSpec& Get(const std::string& upper_name) const;
};

// Reads and validates an operator file. Throws lama::InputError (file:line:col) on bad text.
OperatorLibrary ParseOperators(const std::string& text, const std::string& file);
OperatorLibrary LoadOperators(const std::string& path);

}  // namespace lama::assembly
