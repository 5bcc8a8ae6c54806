#pragma once
// What the feedback planner decides for each motion of an expanded strategy (thesis V.3.1-V.3.2):
// the fully specified LLAMA motion, the contacts the qualitative simulation predicts for it, and
// the tests that follow it. The code generator turns these into LLAMA text, the predictions file
// (docs/predictions.md) lists them.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/common/source_location.h"
#include "engine/model/robot_model.h"
#include "engine/spatial/interval.h"

namespace lama::feedback {

// "PART/COMPONENT/FEATURE", as the simulator's ground truth names contacts (docs/llama.md).
struct FeatureName {
  std::string part;
  std::string component;
  std::string feature;
  // "PART/COMPONENT/FEATURE"; a box body's surface has two ("TABLE/TOP": feature empty).
  std::string ToString() const {
    return part + "/" + component + (feature.empty() ? "" : "/" + feature);
  }
};

enum class ContactRole { kDesired, kAccidental };
std::string_view ToString(ContactRole role);  // "desired", "accidental"

// One potential contact of a motion (V.2.2): the two features, where along the motion's axis it
// may happen (in LOCAL-REF: in, or rad for R), and how it is classified.
struct PredictedContact {
  FeatureName moving;            // a feature of the hand or of what it holds
  FeatureName world;             // a feature of the fixed object it may meet
  spatial::Interval axis_range;  // axis positions at which it may begin (earliest, latest)
  ContactRole role = ContactRole::kAccidental;
  bool ambiguous = false;    // its range overlaps that of a contact with another object (V.2.2 (4))
  bool unavoidable = false;  // it happens for every sampled pose of the uncertainty (V.2.2)
  int samples_touching = 0;  // of `samples` poses of the uncertainty range
  int samples = 0;
};

// What the user is asked about a predicted error (V.3.2, V.6.2), and what was decided.
enum class ErrorDecision { kIgnore, kFatal, kCorrect };
std::string_view ToString(ErrorDecision d);  // "ignore", "fatal", "correct"

struct ErrorQuestion {
  std::string motion;    // the motion's label
  std::string kind;      // "accidental-contact" or "missed-contact"
  std::string question;  // as the thesis's system would have asked it
  ErrorDecision decision = ErrorDecision::kFatal;
  std::string action;  // kCorrect: the user's LLAMA forms
  std::string rule;    // where the decision came from: "default", "policy FILE:LINE"
};

// A single-axis motion, fully specified (V.3.2).
// Two objects standing in contact, as docs/predictions.md writes them: the names sorted.
inline std::pair<std::string, std::string> StandingPair(std::string a, std::string b) {
  if (b < a) std::swap(a, b);
  return {std::move(a), std::move(b)};
}

struct PlannedMotion {
  std::string label;            // "PEG-IN-HOLE/DROP/DROP-INTO/SHIFT"
  std::string plan_step;        // the plan step it comes from, e.g. "(INSERT OBJ1: ...)"
  SourceLocation plan_loc;      // where that step is written
  SourceLocation strategy_loc;  // where the strategy step is written
  Axis axis = Axis::kX;         // X Y Z or RZ, in LOCAL-REF
  bool absolute = false;        // MOVE TO (else CHANGE BY)
  double amount = 0.0;          // CHANGE: the displacement; MOVE: the target (in, rad)
  double start = 0.0;           // predicted axis position at the start (LOCAL-REF)
  double end = 0.0;             // the commanded end position
  // The guard: WHILE (channel < threshold) in the motion's direction, or a WITH goal + servos.
  bool with = false;
  std::string guard_parameter;      // "detect-contact", "emergency-stop", "inserting-force", ...
  double guard_force_n = 0.0;       // > 0: the threshold is this force, computed (N), no parameter
  double torque_arm_in = 0.0;       // RZ: the guard force acts this far from the axis (in)
  std::vector<std::string> servos;  // WITH: "(YFORCE = 0.)", ...
  // WHILE: further tests AND-ed with the guard, for contacts that push along another axis than the
  // motion's (an edge scan's rim meets the face head on: the reaction is along the approach).
  std::vector<std::string> extra_guards;
  // > 0: the motion is made in steps of this size (in) until a contact or its end, a PROG loop:
  // LLAMA gives no speed, and a force move must be as slow as the servos that comply with it.
  bool unguarded = false;  // no force test (opening the fingers: G has no force channel)
  double step = 0.0;
  double resolution = 0.0;  // the axis's resolution (in), where the steps stop short of the end
  // Stepped motions: a contact that stops a step before this reading (on the motion's near side)
  // cannot be the desired one; the loop steps on past it (two extra steps allow for it), the
  // later steps guarded by `pass_guard_parameter` instead of `guard_parameter`.
  std::optional<double> pass_before;
  std::string pass_guard_parameter;
  // Objects that stand in contact throughout this motion besides what the plan's state joins
  // (docs/predictions.md, "standing"): the two parts of an INSERT from its landing on.
  std::vector<std::pair<std::string, std::string>> standing_also;
  // Whether the stepped loop steps on past a contact before `pass_before`.
  bool PassesEarlyContacts() const { return pass_before && !pass_guard_parameter.empty(); }
  bool must_contact = false;         // a desired contact is the goal: (T (ERROR)) if it is missed
  std::string expected_termination;  // "POSITION" or "FORCE"
  std::vector<PredictedContact> contacts;
  std::vector<std::string> explain;  // why each number was chosen (--explain)
  std::vector<ErrorQuestion> questions;
  // Text emitted before the motion (SETQs of readings) and a LLAMA expression replacing `amount`
  // when the amount depends on readings at run time (e.g. MATE's center between two edges).
  std::vector<std::string> before;
  std::string amount_expr;
  std::vector<std::string> after;  // SETQs after the COND
};

}  // namespace lama::feedback
