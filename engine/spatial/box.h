#pragma once
// Boxes aligned with the axes of a frame: the "min-max xyz values" in which the thesis describes
// intersection volumes (IV.1, Fig 4.2), rectangular ranges of positions on constraint planes
// (III.2.5, Fig 3.5) and FINDSPACE areas (III.3.2). A box carries no frame itself: name the frame
// in the variable (`box_G` is aligned with and expressed in G), or use FramedBox (framed_box.h).
//
// Boxes are closed. A box may be flat along an axis (lo == hi): a constraint plane's intercept, or
// a line. Empty when lo > hi along any axis.

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "engine/geometry/rigid_transform.h"
#include "engine/spatial/interval.h"

namespace lama::spatial {

template <int D>
struct BoxN {
  using Vec = Eigen::Matrix<double, D, 1>;
  Vec lo = Vec::Constant(std::numeric_limits<double>::infinity());
  Vec hi = Vec::Constant(-std::numeric_limits<double>::infinity());

  BoxN() = default;
  BoxN(const Vec& lo_in, const Vec& hi_in) : lo(lo_in), hi(hi_in) {}
  static BoxN Empty() { return {}; }
  static BoxN Around(const Vec& center, const Vec& half) { return {center - half, center + half}; }
  static BoxN Point(const Vec& p) { return {p, p}; }
  static BoxN Unbounded() { return {Vec::Constant(-1e6), Vec::Constant(1e6)}; }

  bool IsEmpty() const { return !(lo.array() <= hi.array()).all(); }
  Vec Size() const { return IsEmpty() ? Vec::Zero() : Vec(hi - lo); }
  Vec Center() const { return 0.5 * (lo + hi); }
  Vec HalfSize() const { return 0.5 * Size(); }
  double Volume() const { return IsEmpty() ? 0.0 : Size().prod(); }
  // Number of axes along which the box has positive extent.
  int Dimension() const {
    if (IsEmpty()) return -1;
    return static_cast<int>((hi.array() > lo.array()).count());
  }
  Interval Axis(int k) const { return {lo[k], hi[k]}; }
  void SetAxis(int k, const Interval& i) {
    lo[k] = i.lo;
    hi[k] = i.hi;
  }
  bool Contains(const Vec& p, double tolerance = 0.0) const {
    return (p.array() >= lo.array() - tolerance).all() &&
           (p.array() <= hi.array() + tolerance).all();
  }
  bool Contains(const BoxN& other) const {
    return other.IsEmpty() ||
           ((other.lo.array() >= lo.array()).all() && (other.hi.array() <= hi.array()).all());
  }
  // Closed boxes share at least a point.
  bool Overlaps(const BoxN& other) const {
    return (lo.array() <= other.hi.array()).all() && (other.lo.array() <= hi.array()).all();
  }
  // Full boxes share volume (their interiors meet).
  bool OverlapsInterior(const BoxN& other) const {
    return (lo.array() < other.hi.array()).all() && (other.lo.array() < hi.array()).all();
  }
  BoxN Intersect(const BoxN& other) const { return {lo.cwiseMax(other.lo), hi.cwiseMin(other.hi)}; }
  BoxN Hull(const BoxN& other) const {
    if (IsEmpty()) return other;
    if (other.IsEmpty()) return *this;
    return {lo.cwiseMin(other.lo), hi.cwiseMax(other.hi)};
  }
  BoxN Hull(const Vec& p) const { return Hull(Point(p)); }
  // Grown by r along each axis (shrunk where r < 0).
  BoxN Dilated(const Vec& r) const { return IsEmpty() ? *this : BoxN(lo - r, hi + r); }
  BoxN Dilated(double r) const { return Dilated(Vec::Constant(r)); }
  BoxN Shifted(const Vec& d) const { return IsEmpty() ? *this : BoxN(lo + d, hi + d); }
  // Minkowski sum with another box.
  BoxN Plus(const BoxN& other) const {
    if (IsEmpty() || other.IsEmpty()) return Empty();
    return {lo + other.lo, hi + other.hi};
  }
  bool operator==(const BoxN& other) const { return lo == other.lo && hi == other.hi; }
  std::string ToString() const {
    if (IsEmpty()) return "empty";
    std::string out;
    const char* names = "xyz";
    for (int k = 0; k < D; ++k) {
      out += (k ? " " : "") + std::string(1, names[k]) + " " + Axis(k).ToString();
    }
    return out;
  }
};

using Box2 = BoxN<2>;
using Box3 = BoxN<3>;

// Bounding box of points.
Box3 BoundingBox(const std::vector<Eigen::Vector3d>& points);
// The 8 corners of a box (fewer distinct ones when it is flat).
std::vector<Eigen::Vector3d> Corners(const Box3& box);
// Bounding box in frame A of a box given in frame B: the box of X_AB applied to its corners.
Box3 BoundingBoxInFrame(const Box3& box_B, const RigidTransform& X_AB);
// Whether the axes of B are axes of A up to order and sign (so boxes map to boxes exactly).
bool AxesAligned(const Eigen::Matrix3d& R_AB, double tolerance = 1e-9);

}  // namespace lama::spatial
