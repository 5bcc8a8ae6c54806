#pragma once
// Closed intervals of reals and finite unions of them: the "min and max values" of the thesis's
// ranges (III.2.4), used for positions along one axis, for depths (PARTLY, III.5) and for the
// travel of a single-axis motion over which a contact may happen (V.2.2).
//
// Set operations are regularized where a full interval meets another: subtracting [1, 2] from
// [0, 3] leaves [0, 1] and [2, 3] (the closure of the difference), and two intervals that only
// touch do not intersect in a point. A single point [c, c] given as input is kept as a point: it
// is how a fixed coordinate (a constraint plane's intercept, III.2.3) is written.

#include <limits>
#include <string>
#include <vector>

namespace lama::spatial {

struct Interval {
  double lo = std::numeric_limits<double>::infinity();  // empty by default
  double hi = -std::numeric_limits<double>::infinity();

  Interval() = default;
  Interval(double lo_in, double hi_in) : lo(lo_in), hi(hi_in) {}
  static Interval Point(double x) { return {x, x}; }
  static Interval Empty() { return {}; }
  // The whole line, as far as LAMA's workspaces go (a million inches).
  static Interval Unbounded() { return {-1e6, 1e6}; }

  bool IsEmpty() const { return !(lo <= hi); }
  bool IsPoint() const { return lo == hi; }
  double Length() const { return IsEmpty() ? 0.0 : hi - lo; }
  double Center() const { return 0.5 * (lo + hi); }
  bool Contains(double x, double tolerance = 0.0) const {
    return x >= lo - tolerance && x <= hi + tolerance;
  }
  bool Contains(const Interval& other) const {
    return other.IsEmpty() || (other.lo >= lo && other.hi <= hi);
  }
  // Closed intersection (touching intervals give a point).
  Interval Intersect(const Interval& other) const;
  // Smallest interval containing both.
  Interval Hull(const Interval& other) const;
  // Grown by `r` on both sides (shrunk when r < 0; empty when it shrinks past its center).
  Interval Dilated(double r) const;
  Interval Shifted(double d) const { return IsEmpty() ? *this : Interval(lo + d, hi + d); }
  bool operator==(const Interval&) const = default;
  std::string ToString() const;  // "[lo, hi]", "{c}" or "empty"
};

// A finite union of closed intervals, kept sorted and disjoint.
class IntervalSet {
 public:
  IntervalSet() = default;
  explicit IntervalSet(const Interval& interval);
  explicit IntervalSet(const std::vector<Interval>& intervals);

  const std::vector<Interval>& intervals() const { return intervals_; }
  bool IsEmpty() const { return intervals_.empty(); }
  bool Contains(double x, double tolerance = 0.0) const;
  double Measure() const;  // total length
  Interval Hull() const;

  IntervalSet Union(const IntervalSet& other) const;
  IntervalSet Intersect(const IntervalSet& other) const;
  // Closure of this minus the interior of `other`: points of `other` given as single points
  // remove nothing, and intervals of this that lose everything but their end points vanish.
  IntervalSet Subtract(const IntervalSet& other) const;
  // The closure of `universe` minus this.
  IntervalSet Complement(const Interval& universe) const;
  // The intervals at least `min_length` long.
  IntervalSet AtLeast(double min_length) const;
  std::string ToString() const;

 private:
  void Normalize();
  std::vector<Interval> intervals_;
};

}  // namespace lama::spatial
