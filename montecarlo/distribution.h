#pragma once
// Distributions of the values a Monte-Carlo study varies (`--vary NAME=DIST`, docs/montecarlo.md),
// and the seeds of the trials.
//
//   fixed(V) or V     always V
//   uniform(LO, HI)   uniform in [LO, HI)
//   normal(MEAN, SD)  gaussian; draws outside the parameter's domain are drawn again (a normal
//                     truncated to the domain), so that a clearance is never negative
//
// Values are in the parameter's unit (varied_parameter.h). Draws come from the trial's own
// RandomStream (robots/random_streams.h), one stream per parameter name, so adding a parameter to a
// study does not change the values the others draw.

#include <cstdint>
#include <string>

#include "engine/common/source_location.h"

namespace lama::montecarlo {

struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;  // (lo, ...: lo itself is not allowed
  bool Contains(double v) const { return (lo_open ? v > lo : v >= lo) && v <= hi; }
};

struct Distribution {
  enum class Kind { kFixed, kUniform, kNormal };
  Kind kind = Kind::kFixed;
  double a = 0.0;  // fixed: the value; uniform: LO; normal: MEAN
  double b = 0.0;  // uniform: HI; normal: SD

  bool is_fixed() const { return kind == Kind::kFixed; }
  // "fixed(0.005)", "uniform(0.5, 1.5)", "normal(0, 0.002)": the text ParseDistribution reads.
  std::string ToString() const;
};

// Parses `text`; `where` locates errors (the --vary option, or the study file's line). Checks
// that the distribution can give values in `domain` (a fixed value or uniform bounds outside it,
// a negative SD, a normal whose mean is outside it, are errors).
Distribution ParseDistribution(const std::string& text, const Interval& domain,
                               const SourceLocation& where);

// A draw for trial seed `seed` and parameter `name`, within `domain`.
double Sample(const Distribution& d, const Interval& domain, std::uint64_t seed,
              const std::string& name);

// The seed of replicate `index` of a run seeded `run_seed`: SplitMix64's finalizer applied to the
// run seed and the index, so nearby seeds and indices give unrelated streams.
std::uint64_t TrialSeed(std::uint64_t run_seed, std::int64_t index);

}  // namespace lama::montecarlo
