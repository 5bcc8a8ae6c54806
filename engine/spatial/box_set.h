#pragma once
// Sets of aligned boxes with union, intersection and difference: the thesis's "sets of rectangular
// ranges of values" (III.2.5, Fig 3.5) and its grasp sets, which "can be unioned, intersected and
// differenced" (IV.1.1). All boxes of a set are in one frame (name it in the variable: `free_B`).
//
// The boxes of a set never share interior points. Operations are regularized as IntervalSet's are:
// a difference is the closure of A minus the interior of B (so B's boundary stays in A, which is
// what "no shared volume" needs: touching is allowed), and full boxes that only touch do not
// intersect in a face. Boxes that are flat in the input (a constraint plane, a line) are kept as
// such: flatness is what a fixed coordinate looks like.

#include <functional>
#include <string>
#include <vector>

#include "engine/spatial/box.h"

namespace lama::spatial {

template <int D>
class BoxSetN {
 public:
  using Box = BoxN<D>;
  using Vec = typename Box::Vec;

  BoxSetN() = default;
  explicit BoxSetN(const Box& box);
  // The union of possibly overlapping boxes.
  static BoxSetN FromBoxes(const std::vector<Box>& boxes);

  const std::vector<Box>& boxes() const { return boxes_; }
  std::size_t size() const { return boxes_.size(); }
  bool IsEmpty() const { return boxes_.empty(); }
  bool Contains(const Vec& p, double tolerance = 0.0) const;
  double Volume() const;  // sum of the (disjoint) boxes' volumes
  Box Bounds() const;     // bounding box
  // Highest dimension of its boxes (-1 when empty).
  int Dimension() const;

  BoxSetN Union(const BoxSetN& other) const;
  BoxSetN Intersect(const BoxSetN& other) const;
  BoxSetN Intersect(const Box& box) const { return Intersect(BoxSetN(box)); }
  BoxSetN Subtract(const BoxSetN& other) const;
  BoxSetN Subtract(const Box& box) const { return Subtract(BoxSetN(box)); }
  BoxSetN Complement(const Box& universe) const { return BoxSetN(universe).Subtract(*this); }
  // The exact closed-set difference: this minus the open interior of `other`, keeping the faces
  // and lines left where boxes of `other` fit exactly against each other (a target that fits its
  // gap exactly has a single line of free positions). FINDSPACE and "no shared volume" use it.
  BoxSetN SubtractOpen(const BoxSetN& other) const;
  BoxSetN SubtractOpen(const Box& box) const { return SubtractOpen(BoxSetN(box)); }

  // Each box transformed by `f` and the results unioned (f may return an empty box).
  BoxSetN Map(const std::function<Box(const Box&)>& f) const;
  // Sound erosion: the union of each box shrunk by `r` (a subset of the true erosion).
  BoxSetN ErodedEach(const Box& r) const;
  // Minkowski sum with a box: exact (the sum distributes over a union).
  BoxSetN Plus(const Box& b) const;
  // Boxes at least `size` along every axis.
  BoxSetN AtLeast(const Vec& size) const;
  // Merges pairs of boxes that together form a box, until none does (fewer boxes, same set).
  void Simplify();
  std::string ToString() const;

 private:
  BoxSetN Difference(const BoxSetN& other, bool keep_faces) const;
  void AddDisjoint(const Box& b);  // adds b minus what the set already has
  void DropRedundantFlats();       // flat boxes inside other boxes, and repeats
  std::vector<Box> boxes_;
};

using BoxSet2 = BoxSetN<2>;
using BoxSet3 = BoxSetN<3>;

// The pieces of `a` outside the interior of `b`, up to 2*D boxes: the closure of a minus int b
// (regularized), or with `keep_faces` also the flat faces of a on b's boundary.
template <int D>
std::vector<BoxN<D>> SubtractBox(const BoxN<D>& a, const BoxN<D>& b, bool keep_faces = false);
// Regularized intersection: empty when two boxes that are full along an axis only touch there.
template <int D>
BoxN<D> RegularIntersect(const BoxN<D>& a, const BoxN<D>& b);

}  // namespace lama::spatial
