#pragma once
// Sets of angles on a circle: the orientation ranges of III.2.5 (the rotation of an object about
// the normal of its constraint plane), the theta ranges of annulus sections (IV.7.1.2) and of the
// polar grasp sets (IV.4.2).
//
// The circle has a period: 2*pi for directions, or pi for the Little Robot's symmetric hand, whose
// poses at theta and theta + pi are the same ("all angles are normalized to between 0 and pi
// radians to account for the symmetry in the hand positions", IV.4.2). Angles are radians.

#include <optional>
#include <string>
#include <vector>

#include "engine/spatial/interval.h"

namespace lama::spatial {

// An arc: from `start` counter-clockwise through `width` (0 <= width <= period). A width equal to
// the period is the whole circle.
struct AngleInterval {
  double start = 0.0;
  double width = 0.0;

  double end() const { return start + width; }
  // Whether `angle` lies on the arc on a circle of period `period`.
  bool Contains(double angle, double period, double tolerance = 0.0) const;
  std::string ToString() const;  // degrees
};

// `angle` reduced to [0, period).
double WrapTo(double angle, double period);

class AngleSet {
 public:
  // An empty set on a circle of period `period` (2*pi or pi).
  explicit AngleSet(double period = 6.283185307179586);
  static AngleSet Full(double period = 6.283185307179586);
  static AngleSet Arc(double start, double width, double period = 6.283185307179586);
  static AngleSet Point(double angle, double period = 6.283185307179586);

  double period() const { return period_; }
  bool IsEmpty() const { return set_.IsEmpty(); }
  bool IsFull() const;
  // The single angle of a set that is one point (a fixed orientation), or nothing.
  std::optional<double> SinglePoint() const;
  bool Contains(double angle, double tolerance = 0.0) const;
  double Measure() const { return set_.Measure(); }
  // The set's arcs, an arc crossing angle 0 given as one arc.
  std::vector<AngleInterval> Arcs() const;

  AngleSet Union(const AngleSet& other) const;
  AngleSet Intersect(const AngleSet& other) const;
  AngleSet Subtract(const AngleSet& other) const;
  AngleSet Complement() const;
  // Every angle moved by `delta`.
  AngleSet Shifted(double delta) const;
  // Every angle negated (the same turns about the reversed axis).
  AngleSet Mirrored() const;
  // Each arc grown by `r` at both ends (r >= 0).
  AngleSet Dilated(double r) const;
  // A set of blocked directions (period 2*pi) folded onto the symmetric hand's half circle: angle
  // a in [0, pi) is blocked when a or a + pi is (IV.4.2).
  AngleSet ModHalfTurn() const;

  std::string ToString() const;  // arcs in degrees

 private:
  AngleSet(double period, IntervalSet set) : period_(period), set_(std::move(set)) {}
  void Check(const AngleSet& other) const;
  double period_;
  IntervalSet set_;  // within [0, period]; an arc through 0 is split in two
};

}  // namespace lama::spatial
