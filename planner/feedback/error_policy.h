#pragma once
// The error policy (thesis V.3.2, V.6.2): "whenever a possible error is detected the user is
// informed of it and given three choices: (1) declare the error unlikely and have it be ignored,
// (2) declare it fatal and have it generate an error or (3) specify a corrective action". The
// answers are a YAML file (docs/policy.md) with defaults; `lama compile` lists the questions it
// would have asked and the decision applied to each.

#include <string>
#include <vector>

#include "engine/common/source_location.h"
#include "planner/feedback/motion_plan.h"

namespace lama::feedback {

struct PolicyRule {
  std::string step;    // matches a motion whose label ends with this ("DROP-INTO/ROTATE"); "" any
  std::string kind;    // "accidental-contact", "missed-contact" or "" (both)
  std::string object;  // matches a contact whose world feature starts with this part; "" any
  ErrorDecision decision = ErrorDecision::kFatal;
  std::string action;  // kCorrect: LLAMA forms run in the branch instead of (ERROR)
  SourceLocation loc;
};

struct ErrorPolicy {
  ErrorDecision accidental_default = ErrorDecision::kFatal;
  ErrorDecision missed_default = ErrorDecision::kFatal;
  std::vector<PolicyRule> rules;  // the first matching rule decides
  std::string file;               // empty: the built-in defaults

  // Decides `q` (fills decision, action, rule) for a contact with `world_part` ("" for a missed
  // contact).
  void Decide(ErrorQuestion* q, const std::string& world_part) const;
  // The question for a motion that should touch nothing (V.3.2: (COND ((CONTACT?) (ERROR)))),
  // decided.
  ErrorQuestion TouchNothing(const std::string& motion) const;
};

// Reads a policy file; malformed files are InputErrors at file:line:col.
ErrorPolicy LoadErrorPolicy(const std::string& path);
ErrorPolicy LoadErrorPolicyText(const std::string& text, const std::string& name);

}  // namespace lama::feedback
