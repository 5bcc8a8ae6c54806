#include "llama_runtime/validation.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace lama {
namespace {

bool PairMatches(const PredictedContact& p, const ObservedContact& o) {
  return (FeatureMatches(p.a, o.a) && FeatureMatches(p.b, o.b)) ||
         (FeatureMatches(p.a, o.b) && FeatureMatches(p.b, o.a));
}

// The value of `axis` in the motion's LOCAL-REF, from true robot axis values: LOCAL-REF's axes
// are T's axes permuted and signed ("(-X -Y +Z)"), its origin a point of T.
double LocalValue(const llama::MotionRecord& rec, const AxisValues& axes, Axis axis) {
  const std::string& s = rec.local_ref_axes;
  std::vector<std::pair<int, int>> map;  // local axis i -> (sign, T axis index)
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    if (s[i] != '+' && s[i] != '-') continue;
    const char c = s[i + 1];
    const int t = c == 'X' ? 0 : c == 'Y' ? 1 : c == 'Z' ? 2 : -1;
    if (t >= 0) map.emplace_back(s[i] == '+' ? 1 : -1, t);
  }
  const Axis t_axes[3] = {Axis::kX, Axis::kY, Axis::kZ};
  if (map.size() != 3) return axes[static_cast<std::size_t>(axis)];
  if (axis == Axis::kX || axis == Axis::kY || axis == Axis::kZ) {
    const int i = axis == Axis::kX ? 0 : axis == Axis::kY ? 1 : 2;
    const auto [sign, t] = map[static_cast<std::size_t>(i)];
    return sign * (axes[static_cast<std::size_t>(t_axes[t])] - rec.local_ref_origin[t]);
  }
  if (axis == Axis::kRZ) {
    // The turn of LOCAL-REF's x about T's z.
    const auto [sign, t] = map[0];
    const double kPi = 3.14159265358979323846;
    const double yaw = t == 0 ? (sign > 0 ? 0.0 : kPi) : (sign > 0 ? kPi / 2 : -kPi / 2);
    return std::remainder(axes[static_cast<std::size_t>(Axis::kRZ)] - yaw, 2 * kPi);
  }
  return axes[static_cast<std::size_t>(axis)];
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
  for (std::size_t ri = 0; ri < records.size(); ++ri) {
    const llama::MotionRecord& rec = records[ri];
    // A statement executed again right after itself (a motion made in steps by a PROG loop) is
    // judged by its last execution: the earlier steps end by POSITION and miss nothing.
    const bool repeated = ri + 1 < records.size() &&
                          records[ri + 1].source.line == rec.source.line &&
                          records[ri + 1].source.col == rec.source.col &&
                          records[ri + 1].source.file == rec.source.file;
    MotionValidation mv;
    mv.index = rec.index;
    mv.source = rec.source;
    mv.statement = rec.statement;
    mv.observed = rec.result.termination;
    const PredictedMotion* pm = predictions.Find(rec.source.line, rec.source.col);
    mv.predicted = pm != nullptr;
    // A motion of a predicted motion's prelude (backing off before it) is not predicted, but what
    // stands in contact through that motion stands through its prelude too.
    const PredictedMotion* prelude_of =
        pm == nullptr ? predictions.PreludeOf(rec.source.line) : nullptr;
    if (prelude_of != nullptr) mv.prelude_of_line = prelude_of->source.line;
    std::vector<bool> used;
    if (pm != nullptr) {
      mv.expected = pm->expected;
      mv.termination_ok =
          pm->expected.empty() || (repeated && mv.observed == Termination::kPosition) ||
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
          // The ranges are in the axes as the program reads them (the true axes differ by the
          // positioning error, up to the axis's accuracy).
          const double value = p.local_ref ? LocalValue(rec, o.readings_at_first, p.axis)
                                           : o.readings_at_first[static_cast<std::size_t>(p.axis)];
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
      } else if (const PredictedMotion* stands = pm != nullptr ? pm : prelude_of;
                 stands != nullptr && stands->Standing(o.a, o.b)) {
        mv.standing.push_back(v);
      } else {
        mv.unexpected.push_back(v);
      }
    }
    if (pm != nullptr) {
      for (std::size_t k = 0; k < pm->contacts.size(); ++k) {
        const PredictedContact& p = pm->contacts[k];
        if (used[k] || !p.desired || repeated || !pm->must_contact) continue;
        // Ambiguous desired contacts are alternatives (Fig 5.13: the readings cannot tell them
        // apart): one of them observed is enough.
        bool alternative_seen = false;
        for (std::size_t j = 0; j < pm->contacts.size(); ++j) {
          if (j != k && used[j] && p.ambiguous && pm->contacts[j].ambiguous &&
              pm->contacts[j].desired)
            alternative_seen = true;
        }
        if (alternative_seen) continue;
        mv.missed.push_back(ContactVerdict{p.a, p.b, 0.0, static_cast<int>(k), true});
      }
    }
    report.matched += static_cast<int>(mv.matched.size());
    report.standing += static_cast<int>(mv.standing.size());
    report.unexpected += static_cast<int>(mv.unexpected.size());
    report.missed += static_cast<int>(mv.missed.size());
    report.motions.push_back(std::move(mv));
  }
  return report;
}

}  // namespace lama
