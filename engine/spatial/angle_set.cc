#include "engine/spatial/angle_set.h"

#include <cmath>
#include <cstdio>

#include "engine/common/error.h"
#include "engine/common/units.h"

namespace lama::spatial {

double WrapTo(double angle, double period) {
  double a = std::fmod(angle, period);
  if (a < 0) a += period;
  if (a >= period) a -= period;
  return a;
}

bool AngleInterval::Contains(double angle, double period, double tolerance) const {
  if (width >= period - tolerance) return true;
  const double d = WrapTo(angle - start, period);
  return d <= width + tolerance || d >= period - tolerance;
}

std::string AngleInterval::ToString() const {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.4g, %.4g] deg", ToDegrees(start) + 0.0,
                ToDegrees(end()) + 0.0);
  return buf;
}

AngleSet::AngleSet(double period) : period_(period) { LAMA_CHECK(period > 0); }

AngleSet AngleSet::Full(double period) { return AngleSet(period, IntervalSet({0.0, period})); }

AngleSet AngleSet::Arc(double start, double width, double period) {
  if (width < 0) return AngleSet(period);
  if (width >= period) return Full(period);
  const double s = WrapTo(start, period);
  if (s + width <= period) return AngleSet(period, IntervalSet({s, s + width}));
  return AngleSet(period,
                  IntervalSet(std::vector<Interval>{{s, period}, {0.0, s + width - period}}));
}

AngleSet AngleSet::Point(double angle, double period) { return Arc(angle, 0.0, period); }

bool AngleSet::IsFull() const {
  return set_.intervals().size() == 1 && set_.intervals()[0].lo <= 0 &&
         set_.intervals()[0].hi >= period_;
}

std::optional<double> AngleSet::SinglePoint() const {
  const auto& iv = set_.intervals();
  if (iv.size() == 1 && iv[0].IsPoint()) return iv[0].lo;
  // A point at angle 0 may be stored at both ends.
  if (iv.size() == 2 && iv[0].IsPoint() && iv[1].IsPoint() && iv[0].lo == 0 &&
      iv[1].lo == period_) {
    return 0.0;
  }
  return std::nullopt;
}

bool AngleSet::Contains(double angle, double tolerance) const {
  const double a = WrapTo(angle, period_);
  return set_.Contains(a, tolerance) || set_.Contains(a + period_, tolerance) ||
         set_.Contains(a - period_, tolerance);
}

std::vector<AngleInterval> AngleSet::Arcs() const {
  std::vector<AngleInterval> arcs;
  for (const Interval& i : set_.intervals()) arcs.push_back({i.lo, i.hi - i.lo});
  if (IsFull()) return {{0.0, period_}};
  // Join an arc ending at the period with one starting at 0.
  if (arcs.size() >= 2 && arcs.front().start <= 0 && arcs.back().end() >= period_) {
    AngleInterval joined{arcs.back().start, arcs.back().width + arcs.front().width};
    arcs.erase(arcs.begin());
    arcs.back() = joined;
  }
  return arcs;
}

void AngleSet::Check(const AngleSet& other) const {
  LAMA_CHECK_MSG(std::abs(period_ - other.period_) < 1e-12,
                 "angle sets on circles of different periods");
}

AngleSet AngleSet::Union(const AngleSet& other) const {
  Check(other);
  return AngleSet(period_, set_.Union(other.set_));
}

AngleSet AngleSet::Intersect(const AngleSet& other) const {
  Check(other);
  return AngleSet(period_, set_.Intersect(other.set_));
}

AngleSet AngleSet::Subtract(const AngleSet& other) const {
  Check(other);
  return AngleSet(period_, set_.Subtract(other.set_));
}

AngleSet AngleSet::Complement() const { return Full(period_).Subtract(*this); }

AngleSet AngleSet::Shifted(double delta) const {
  AngleSet out(period_);
  for (const AngleInterval& a : Arcs()) out = out.Union(Arc(a.start + delta, a.width, period_));
  return out;
}

AngleSet AngleSet::Mirrored() const {
  AngleSet out(period_);
  for (const AngleInterval& a : Arcs()) out = out.Union(Arc(-a.end(), a.width, period_));
  return out;
}

AngleSet AngleSet::Dilated(double r) const {
  LAMA_CHECK(r >= 0);
  AngleSet out(period_);
  for (const AngleInterval& a : Arcs()) out = out.Union(Arc(a.start - r, a.width + 2 * r, period_));
  return out;
}

AngleSet AngleSet::ModHalfTurn() const {
  LAMA_CHECK_MSG(std::abs(period_ - 2 * kPi) < 1e-12, "ModHalfTurn needs a set of period 2*pi");
  std::vector<Interval> folded;
  for (const Interval& i : set_.intervals()) {
    const Interval low = i.Intersect({0.0, kPi});
    const Interval high = i.Intersect({kPi, 2 * kPi});
    if (!low.IsEmpty()) folded.push_back(low);
    if (!high.IsEmpty()) folded.push_back(high.Shifted(-kPi));
  }
  return AngleSet(kPi, IntervalSet(folded));
}

std::string AngleSet::ToString() const {
  if (IsEmpty()) return "none";
  if (IsFull()) return "any";
  if (auto p = SinglePoint()) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.4g deg", ToDegrees(*p) + 0.0);
    return buf;
  }
  std::string out;
  for (const AngleInterval& a : Arcs()) out += (out.empty() ? "" : " U ") + a.ToString();
  return out;
}

}  // namespace lama::spatial
