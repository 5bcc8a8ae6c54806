#include "engine/spatial/bvh.h"

#include <algorithm>
#include <numeric>

namespace lama::spatial {
namespace {
constexpr int kLeafSize = 2;
}

AabbTree::AabbTree(const std::vector<Box3>& boxes) : boxes_(boxes) {
  items_.resize(boxes.size());
  std::iota(items_.begin(), items_.end(), 0);
  if (!items_.empty()) Build(0, static_cast<int>(items_.size()), 1);
}

int AabbTree::Build(int first, int count, int depth) {
  depth_ = std::max(depth_, depth);
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Box3 box;
  Box3 centers;
  for (int i = first; i < first + count; ++i) {
    const Box3& b = boxes_[static_cast<std::size_t>(items_[static_cast<std::size_t>(i)])];
    box = box.Hull(b);
    centers = centers.Hull(b.Center());
  }
  nodes_[static_cast<std::size_t>(index)].box = box;
  if (count <= kLeafSize) {
    nodes_[static_cast<std::size_t>(index)].first = first;
    nodes_[static_cast<std::size_t>(index)].count = count;
    return index;
  }
  // Median split along the axis where the centers spread most.
  int axis = 0;
  centers.Size().maxCoeff(&axis);
  const int half = count / 2;
  auto begin = items_.begin() + first;
  std::nth_element(begin, begin + half, begin + count, [&](int a, int b) {
    return boxes_[static_cast<std::size_t>(a)].Center()[axis] <
           boxes_[static_cast<std::size_t>(b)].Center()[axis];
  });
  const int left = Build(first, half, depth + 1);
  const int right = Build(first + half, count - half, depth + 1);
  nodes_[static_cast<std::size_t>(index)].left = left;
  nodes_[static_cast<std::size_t>(index)].right = right;
  return index;
}

long long AabbTree::Query(const Box3& query, const std::function<void(int)>& visit) const {
  if (nodes_.empty() || query.IsEmpty()) return 0;
  long long visited = 0;
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const Node& node = nodes_[static_cast<std::size_t>(stack.back())];
    stack.pop_back();
    ++visited;
    if (!node.box.Overlaps(query)) continue;
    if (node.left < 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int item = items_[static_cast<std::size_t>(i)];
        if (boxes_[static_cast<std::size_t>(item)].Overlaps(query)) visit(item);
      }
      continue;
    }
    stack.push_back(node.left);
    stack.push_back(node.right);
  }
  return visited;
}

}  // namespace lama::spatial
