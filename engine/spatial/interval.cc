#include "engine/spatial/interval.h"

#include <algorithm>
#include <cstdio>

namespace lama::spatial {

Interval Interval::Intersect(const Interval& other) const {
  return {std::max(lo, other.lo), std::min(hi, other.hi)};
}

Interval Interval::Hull(const Interval& other) const {
  if (IsEmpty()) return other;
  if (other.IsEmpty()) return *this;
  return {std::min(lo, other.lo), std::max(hi, other.hi)};
}

Interval Interval::Dilated(double r) const {
  if (IsEmpty()) return *this;
  return {lo - r, hi + r};
}

std::string Interval::ToString() const {
  char buf[96];
  if (IsEmpty()) return "empty";
  if (IsPoint()) {
    std::snprintf(buf, sizeof buf, "{%.6g}", lo + 0.0);
  } else {
    std::snprintf(buf, sizeof buf, "[%.6g, %.6g]", lo + 0.0, hi + 0.0);
  }
  return buf;
}

IntervalSet::IntervalSet(const Interval& interval) {
  if (!interval.IsEmpty()) intervals_.push_back(interval);
}

IntervalSet::IntervalSet(const std::vector<Interval>& intervals) {
  for (const Interval& i : intervals) {
    if (!i.IsEmpty()) intervals_.push_back(i);
  }
  Normalize();
}

void IntervalSet::Normalize() {
  std::sort(intervals_.begin(), intervals_.end(),
            [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
  std::vector<Interval> merged;
  for (const Interval& i : intervals_) {
    if (!merged.empty() && i.lo <= merged.back().hi) {
      merged.back().hi = std::max(merged.back().hi, i.hi);
    } else {
      merged.push_back(i);
    }
  }
  intervals_ = std::move(merged);
}

bool IntervalSet::Contains(double x, double tolerance) const {
  for (const Interval& i : intervals_) {
    if (i.Contains(x, tolerance)) return true;
  }
  return false;
}

double IntervalSet::Measure() const {
  double total = 0;
  for (const Interval& i : intervals_) total += i.Length();
  return total;
}

Interval IntervalSet::Hull() const {
  if (intervals_.empty()) return Interval::Empty();
  return {intervals_.front().lo, intervals_.back().hi};
}

IntervalSet IntervalSet::Union(const IntervalSet& other) const {
  IntervalSet out;
  out.intervals_ = intervals_;
  out.intervals_.insert(out.intervals_.end(), other.intervals_.begin(), other.intervals_.end());
  out.Normalize();
  return out;
}

IntervalSet IntervalSet::Intersect(const IntervalSet& other) const {
  IntervalSet out;
  for (const Interval& a : intervals_) {
    for (const Interval& b : other.intervals_) {
      const Interval c = a.Intersect(b);
      if (c.IsEmpty()) continue;
      // Regularized: two intervals of positive length that only touch share no length.
      if (c.IsPoint() && !a.IsPoint() && !b.IsPoint()) continue;
      out.intervals_.push_back(c);
    }
  }
  out.Normalize();
  return out;
}

IntervalSet IntervalSet::Subtract(const IntervalSet& other) const {
  std::vector<Interval> pieces = intervals_;
  for (const Interval& b : other.intervals_) {
    if (b.IsPoint()) continue;  // a point has no interior
    std::vector<Interval> next;
    for (const Interval& a : pieces) {
      // Only the open interval (b.lo, b.hi) is removed.
      if (!(b.lo < a.hi && b.hi > a.lo)) {
        next.push_back(a);
        continue;
      }
      if (a.IsPoint()) continue;  // inside the interior of b
      if (a.lo < b.lo) next.push_back({a.lo, b.lo});
      if (a.hi > b.hi) next.push_back({b.hi, a.hi});
    }
    pieces = std::move(next);
  }
  return IntervalSet(pieces);
}

IntervalSet IntervalSet::Complement(const Interval& universe) const {
  return IntervalSet(universe).Subtract(*this);
}

IntervalSet IntervalSet::AtLeast(double min_length) const {
  IntervalSet out;
  for (const Interval& i : intervals_) {
    if (i.Length() >= min_length) out.intervals_.push_back(i);
  }
  return out;
}

std::string IntervalSet::ToString() const {
  if (intervals_.empty()) return "empty";
  std::string out;
  for (const Interval& i : intervals_) out += (out.empty() ? "" : " U ") + i.ToString();
  return out;
}

}  // namespace lama::spatial
