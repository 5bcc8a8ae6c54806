#include "llama_runtime/validation.h"

#include <algorithm>

namespace lama {
namespace {

bool PairMatches(const PredictedContact& p, const ObservedContact& o) {
  return (FeatureMatches(p.a, o.a) && FeatureMatches(p.b, o.b)) ||
         (FeatureMatches(p.a, o.b) && FeatureMatches(p.b, o.a));
}

}  // namespace

bool ValidationReport::passed() const {
  if (missed > 0) return false;
  return std::all_of(motions.begin(), motions.end(),
                     [](const MotionValidation& m) { return m.termination_ok; });
}

ValidationReport Validate(const Predictions& predictions,
                          const std::vector<llama::MotionRecord>& records, double tolerance) {
  ValidationReport report;
  for (const llama::MotionRecord& rec : records) {
    MotionValidation mv;
    mv.index = rec.index;
    mv.source = rec.source;
    mv.statement = rec.statement;
    mv.observed = rec.result.termination;
    const PredictedMotion* pm = predictions.Find(rec.source.line, rec.source.col);
    mv.predicted = pm != nullptr;
    std::vector<bool> used;
    if (pm != nullptr) {
      mv.expected = pm->expected;
      mv.termination_ok =
          pm->expected.empty() ||
          std::find(pm->expected.begin(), pm->expected.end(), mv.observed) != pm->expected.end();
      used.assign(pm->contacts.size(), false);
      report.predicted += static_cast<int>(pm->contacts.size());
    }
    for (const ObservedContact& o : rec.contacts) {
      ++report.observed;
      ContactVerdict v{o.a, o.b, 0.0, -1, false};
      if (pm != nullptr) {
        for (std::size_t k = 0; k < pm->contacts.size(); ++k) {
          const PredictedContact& p = pm->contacts[k];
          if (!PairMatches(p, o)) continue;
          const double value = o.axes_at_first[static_cast<std::size_t>(p.axis)];
          v.axis_value = value;
          if (value < p.min - tolerance || value > p.max + tolerance) continue;
          v.prediction = static_cast<int>(k);
          v.desired = p.desired;
          used[k] = true;
          break;
        }
      }
      if (v.prediction >= 0) {
        mv.matched.push_back(v);
      } else {
        mv.unexpected.push_back(v);
      }
    }
    if (pm != nullptr) {
      for (std::size_t k = 0; k < pm->contacts.size(); ++k) {
        const PredictedContact& p = pm->contacts[k];
        if (used[k] || !p.desired) continue;
        mv.missed.push_back(ContactVerdict{p.a, p.b, 0.0, static_cast<int>(k), true});
      }
    }
    report.matched += static_cast<int>(mv.matched.size());
    report.unexpected += static_cast<int>(mv.unexpected.size());
    report.missed += static_cast<int>(mv.missed.size());
    report.motions.push_back(std::move(mv));
  }
  return report;
}

}  // namespace lama
