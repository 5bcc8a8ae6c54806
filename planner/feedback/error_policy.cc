#include "planner/feedback/error_policy.h"

#include <fmt/format.h>

#include "engine/common/error.h"
#include "engine/common/text.h"
#include "engine/model/yaml_io.h"
#include "llama_runtime/reader/sexpr.h"

namespace lama::feedback {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

ErrorDecision GetDecision(const yaml::Document& doc, const YAML::Node& node,
                          std::string_view what) {
  const std::string v = yaml::GetString(doc, node, what);
  if (v == "ignore") return ErrorDecision::kIgnore;
  if (v == "fatal") return ErrorDecision::kFatal;
  if (v == "correct") return ErrorDecision::kCorrect;
  doc.Fail(node, fmt::format("{}: expected ignore, fatal or correct, got '{}'", what, v));
}

ErrorPolicy Parse(const yaml::Document& doc) {
  ErrorPolicy p;
  p.file = doc.path;
  const YAML::Node& root = doc.root;
  if (!root.IsMap()) doc.Fail(root, "an error policy must be a mapping (docs/policy.md)");
  yaml::CheckKeys(doc, root, "error policy", {"lama", "defaults", "rules"});
  const YAML::Node kind = yaml::Required(doc, root, "lama", "error policy");
  if (yaml::GetString(doc, kind, "lama") != "error-policy")
    doc.Fail(kind, "expected 'lama: error-policy'");
  if (const YAML::Node d = yaml::Optional(root, "defaults")) {
    yaml::CheckKeys(doc, d, "defaults", {"accidental-contact", "missed-contact"});
    if (const YAML::Node a = yaml::Optional(d, "accidental-contact"))
      p.accidental_default = GetDecision(doc, a, "accidental-contact");
    if (const YAML::Node m = yaml::Optional(d, "missed-contact"))
      p.missed_default = GetDecision(doc, m, "missed-contact");
  }
  if (const YAML::Node rules = yaml::Optional(root, "rules")) {
    if (!rules.IsSequence()) doc.Fail(rules, "rules: expected a list");
    for (const YAML::Node& r : rules) {
      yaml::CheckKeys(doc, r, "rule", {"step", "kind", "object", "decision", "action"});
      PolicyRule rule;
      rule.loc = doc.Where(r);
      if (const YAML::Node s = yaml::Optional(r, "step"))
        rule.step = ToUpper(yaml::GetString(doc, s, "step"));
      if (const YAML::Node k = yaml::Optional(r, "kind")) {
        rule.kind = yaml::GetString(doc, k, "kind");
        if (rule.kind != "accidental-contact" && rule.kind != "missed-contact")
          doc.Fail(k, "kind: expected accidental-contact or missed-contact");
      }
      if (const YAML::Node o = yaml::Optional(r, "object"))
        rule.object = ToUpper(yaml::GetString(doc, o, "object"));
      rule.decision = GetDecision(doc, yaml::Required(doc, r, "decision", "rule"), "decision");
      if (const YAML::Node a = yaml::Optional(r, "action")) {
        rule.action = yaml::GetString(doc, a, "action");
        // The action must at least read as LLAMA forms; `lama compile` checks the whole program.
        try {
          (void)sexpr::ReadAll(rule.action, doc.path);
        } catch (const InputError& e) {
          doc.Fail(a, "action: not LLAMA forms: " + e.message());
        }
      }
      if (rule.decision == ErrorDecision::kCorrect && rule.action.empty())
        doc.Fail(r, "decision 'correct' needs an action (LLAMA forms)");
      p.rules.push_back(std::move(rule));
    }
  }
  return p;
}

}  // namespace

std::string_view ToString(ErrorDecision d) {
  switch (d) {
    case ErrorDecision::kIgnore:
      return "ignore";
    case ErrorDecision::kFatal:
      return "fatal";
    case ErrorDecision::kCorrect:
      return "correct";
  }
  return "?";
}

std::string_view ToString(ContactRole role) {
  return role == ContactRole::kDesired ? "desired" : "accidental";
}

void ErrorPolicy::Decide(ErrorQuestion* q, const std::string& world_part) const {
  for (const PolicyRule& r : rules) {
    if (!r.step.empty() && !EndsWith(q->motion, r.step)) continue;
    if (!r.kind.empty() && r.kind != q->kind) continue;
    if (!r.object.empty() && world_part.rfind(r.object, 0) != 0) continue;
    q->decision = r.decision;
    q->action = r.action;
    q->rule = fmt::format("{}:{}", r.loc.file, r.loc.line);
    return;
  }
  q->decision = q->kind == "missed-contact" ? missed_default : accidental_default;
  q->rule = file.empty() ? "built-in default" : file + " defaults";
}

ErrorPolicy LoadErrorPolicy(const std::string& path) { return Parse(yaml::LoadFile(path)); }

ErrorPolicy LoadErrorPolicyText(const std::string& text, const std::string& name) {
  return Parse(yaml::LoadText(text, name));
}

ErrorQuestion ErrorPolicy::TouchNothing(const std::string& motion) const {
  ErrorQuestion q;
  q.motion = motion;
  q.kind = "accidental-contact";
  q.question = fmt::format(
      "{} should touch nothing; if it stops on a contact: ignore, fatal, or correct?", motion);
  Decide(&q, "");
  return q;
}

}  // namespace lama::feedback
