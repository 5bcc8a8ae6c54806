#pragma once
// The strategy language of thesis V.1.3 (Fig 5.3): assembly strategies as data files read with the
// LLAMA reader, so that a user adds a strategy by writing a file, without recompiling.
//
//   (STRATEGY DROP-INTO (PEG HOLE)
//     (TYPE (PEG CYL) (HOLE CYL-HOLE))
//     (REFERENCE (ALIGNED&CENTERED (REFERENCE X) (HOLE FRONT)))
//     (PRE-REQS (CLEARANCE < 0.01))
//     (INITIAL (AND (ALIGNED&CENTERED (PEG FRONT) (HOLE FRONT)) (IN-FRONT-OF PEG HOLE)))
//     (ROTATE : (CHANGE R BY (RADIAN 0.1))
//       SUCH-THAT (ALMOST (ALIGNED- PEG HOLE) (RADIAN 0.1)))
//     (SHIFT : (CHANGE Y) SUCH-THAT (LEFT-OF (PEG CENTER) (HOLE CENTER)))
//     (LANDING : (CHANGE X) SUCH-THAT (CONTACT (PEG FRONT) (HOLE FRONT))))
//
// A step is `(NAME : BODY [SUCH-THAT CONSTRAINT])` where BODY is a motion
// `(CHANGE axis [BY amount] [WITH|WHILE force-option])` or `(MOVE axis [TO position] [...])`, a
// `(SIMULT motion ...)`, a `(SETQ variable expression)`, or a call to another strategy
// `(DROP-INTO PEG HOLE)`, expanded as a macro (V.1.3). Motions are motions of the features of the
// object in the hand, in the strategy's REFERENCE frame (V.1.2), along its axes X Y Z and about R
// (its z); the feedback planner turns them into LLAMA motions in the manipulator's frame and fills
// in what is missing (amounts, force thresholds, error tests). The format is documented in
// docs/strategies.md.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/common/source_location.h"
#include "engine/model/robot_model.h"
#include "llama_runtime/reader/sexpr.h"

namespace lama {

enum class MotionVerb { kChange, kMove };
enum class ForceGuard { kNone, kWhile, kWith };

// One single-axis motion of a strategy step.
struct MotionSpec {
  MotionVerb verb = MotionVerb::kChange;
  Axis axis = Axis::kX;               // X Y Z R (= RZ) in the reference frame; G, VG, VRY
  std::optional<sexpr::Node> amount;  // BY amount / TO position; absent: the planner chooses
  ForceGuard guard = ForceGuard::kNone;
  std::optional<sexpr::Node> force;  // the force option (AND/OR/NOT of tests)
  SourceLocation loc;
};

struct StrategyStep {
  enum class Kind { kMotion, kSimult, kSetq, kCall };
  std::string name;  // the step's tag (V.1.3: used for transfer of control)
  Kind kind = Kind::kMotion;
  std::vector<MotionSpec> motions;   // kMotion: one; kSimult: several
  std::string variable;              // kSetq
  std::optional<sexpr::Node> value;  // kSetq
  std::string callee;                // kCall: the strategy called
  std::vector<sexpr::Node> call_args;
  std::optional<sexpr::Node> such_that;  // the constraints the step establishes
  SourceLocation loc;
};

struct StrategyArg {
  std::string name;  // upper-cased
  std::string type;  // CYL, CYL-HOLE, CUBOID, CUBOID-HOLE, or PART (any object)
};

struct Strategy {
  std::string name;
  std::vector<StrategyArg> args;
  std::optional<sexpr::Node> reference;  // the REFERENCE frame's defining constraint
  std::vector<sexpr::Node> prereqs;      // PRE-REQS tests, e.g. (CLEARANCE < 0.01)
  std::optional<sexpr::Node> initial;    // INITIAL constraints on the arguments
  std::vector<StrategyStep> steps;
  std::string doc;  // (DOC "...") if given
  SourceLocation loc;

  int ArgIndex(const std::string& upper_name) const;
};

// A primitive step after macro expansion: the step, the chain of calls that led to it, and the
// binding of the innermost strategy's arguments to the outermost call's objects.
struct ExpandedStep {
  const Strategy* strategy = nullptr;  // the strategy the step belongs to
  const StrategyStep* step = nullptr;
  std::vector<std::string> path;  // e.g. {"PEG-IN-HOLE", "DROP", "DROP-INTO", "SHIFT"}
  std::map<std::string, sexpr::Node> bindings;  // argument name -> the caller's expression
  std::string Label() const;                    // "PEG-IN-HOLE/DROP/SHIFT"
};

class StrategyLibrary {
 public:
  // Reads every *.lisp file of `dir` (sorted by name). Throws InputError, located, for malformed
  // strategies, duplicate names, calls to unknown strategies, wrong arity and recursive calls.
  static StrategyLibrary LoadDirectory(const std::string& dir);
  // Adds the strategies of one file or text; call Validate() after the last one.
  void AddFile(const std::string& path);
  void AddText(const std::string& text, const std::string& name);
  void Validate() const;

  const Strategy* Find(const std::string& upper_name) const;
  std::vector<std::string> Names() const;

  // Expands a call: the flat sequence of primitive steps (motions, SIMULTs, SETQs) with the
  // strategy's arguments bound to `args`, calls expanded as macros (V.1.3).
  std::vector<ExpandedStep> Expand(const std::string& name,
                                   const std::vector<sexpr::Node>& args) const;

 private:
  std::map<std::string, Strategy> strategies_;
};

// Parses one (STRATEGY ...) form.
Strategy ParseStrategy(const sexpr::Node& form);

}  // namespace lama
