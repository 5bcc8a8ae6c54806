#include "montecarlo/distribution.h"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "engine/common/error.h"
#include "engine/common/text.h"
#include "robots/random_streams.h"

namespace lama::montecarlo {
namespace {

double ParseNumber(const std::string& text, const std::string& whole, const SourceLocation& where) {
  const std::string t = Trim(text);
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(t, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (t.empty() || used != t.size() || !std::isfinite(v)) {
    throw InputError(where, "'" + whole + "': '" + t + "' is not a number");
  }
  return v;
}

std::string DomainText(const Interval& d) {
  return fmt::format("{}{}, {}]", d.lo_open ? "(" : "[", d.lo, d.hi);
}

std::uint64_t Finalize(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

std::string Distribution::ToString() const {
  switch (kind) {
    case Kind::kFixed:
      return fmt::format("fixed({})", a);
    case Kind::kUniform:
      return fmt::format("uniform({}, {})", a, b);
    case Kind::kNormal:
      return fmt::format("normal({}, {})", a, b);
  }
  return "";
}

Distribution ParseDistribution(const std::string& text, const Interval& domain,
                               const SourceLocation& where) {
  const std::string t = Trim(text);
  Distribution d;
  const std::size_t open = t.find('(');
  if (open == std::string::npos) {
    d.a = ParseNumber(t, t, where);
  } else {
    if (t.back() != ')') throw InputError(where, "'" + t + "': expected ')' at the end");
    const std::string kind = ToLower(Trim(t.substr(0, open)));
    std::vector<std::string> args;
    std::string inner = t.substr(open + 1, t.size() - open - 2);
    for (std::size_t start = 0;;) {
      const std::size_t comma = inner.find(',', start);
      args.push_back(
          inner.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    const std::size_t want = kind == "fixed" ? 1 : 2;
    if (kind != "fixed" && kind != "uniform" && kind != "normal") {
      throw InputError(where, "'" + t + "': unknown distribution '" + kind +
                                  "' (fixed(V), uniform(LO, HI), normal(MEAN, SD))");
    }
    if (args.size() != want) {
      throw InputError(
          where, fmt::format("'{}': {} takes {} number{}", t, kind, want, want == 1 ? "" : "s"));
    }
    d.kind = kind == "fixed"     ? Distribution::Kind::kFixed
             : kind == "uniform" ? Distribution::Kind::kUniform
                                 : Distribution::Kind::kNormal;
    d.a = ParseNumber(args[0], t, where);
    if (want == 2) d.b = ParseNumber(args[1], t, where);
  }
  const std::string in = " must lie in " + DomainText(domain);
  switch (d.kind) {
    case Distribution::Kind::kFixed:
      if (!domain.Contains(d.a)) throw InputError(where, "'" + t + "': the value" + in);
      break;
    case Distribution::Kind::kUniform:
      if (!(d.a < d.b)) throw InputError(where, "'" + t + "': uniform needs LO < HI");
      if (!domain.Contains(d.a) || !domain.Contains(d.b)) {
        throw InputError(where, "'" + t + "': both bounds" + in);
      }
      break;
    case Distribution::Kind::kNormal:
      if (!(d.b >= 0)) throw InputError(where, "'" + t + "': the SD must be >= 0");
      if (!domain.Contains(d.a)) throw InputError(where, "'" + t + "': the mean" + in);
      break;
  }
  return d;
}

double Sample(const Distribution& d, const Interval& domain, std::uint64_t seed,
              const std::string& name) {
  if (d.kind == Distribution::Kind::kFixed) return d.a;
  RandomStream stream(seed, "montecarlo:" + name);
  if (d.kind == Distribution::Kind::kUniform) return stream.Uniform(d.a, d.b);
  // Truncated to the domain by drawing again; the mean lies in it, so at least half of the draws
  // (of a symmetric bound) are accepted and the loop ends. Bounded all the same.
  for (int i = 0; i < 1000; ++i) {
    const double v = d.a + d.b * stream.Gaussian();
    if (domain.Contains(v)) return v;
  }
  return d.a;
}

std::uint64_t TrialSeed(std::uint64_t run_seed, std::int64_t index) {
  return Finalize(Finalize(run_seed) +
                  0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(index + 1));
}

}  // namespace lama::montecarlo
