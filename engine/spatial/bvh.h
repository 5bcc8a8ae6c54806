#pragma once
// A bounding-volume tree of axis-aligned boxes in W: the broadphase of INTERSECTION.
//
// The thesis stored space itself (Appendix 2's list representation: rows of x intervals, each a
// list of y intervals holding object numbers) so that intersecting was a lookup in the cells an
// object covers. Here the objects are stored exactly, as convex polyhedra, and this tree of their
// bounding boxes finds the few whose boxes overlap a query's in O(log n + k); the exact clipping
// is then done only for those pairs. See the README's "Spatial modeling" section for the
// comparison.

#include <functional>
#include <vector>

#include "engine/spatial/box.h"

namespace lama::spatial {

class AabbTree {
 public:
  AabbTree() = default;
  // `boxes[i]` is item i's box; items are reported by index.
  explicit AabbTree(const std::vector<Box3>& boxes);

  // Calls `visit(i)` for every item whose (closed) box overlaps `query`; returns the number of
  // tree nodes visited (the broadphase's work).
  long long Query(const Box3& query, const std::function<void(int)>& visit) const;
  std::size_t size() const { return items_.size(); }
  int depth() const { return depth_; }

 private:
  struct Node {
    Box3 box;
    int left = -1;  // children (internal) or -1
    int right = -1;
    int first = 0;  // leaf: items_[first, first + count)
    int count = 0;
  };
  int Build(int first, int count, int depth);
  std::vector<Node> nodes_;
  std::vector<int> items_;
  std::vector<Box3> boxes_;
  int depth_ = 0;
};

}  // namespace lama::spatial
