#include "engine/spatial/box_set.h"

#include <algorithm>
#include <cmath>

namespace lama::spatial {

// --- box.h helpers ---

Box3 BoundingBox(const std::vector<Eigen::Vector3d>& points) {
  Box3 box;
  for (const Eigen::Vector3d& p : points) box = box.Hull(p);
  return box;
}

std::vector<Eigen::Vector3d> Corners(const Box3& box) {
  std::vector<Eigen::Vector3d> out;
  if (box.IsEmpty()) return out;
  for (int i = 0; i < 8; ++i) {
    out.emplace_back((i & 1) ? box.hi.x() : box.lo.x(), (i & 2) ? box.hi.y() : box.lo.y(),
                     (i & 4) ? box.hi.z() : box.lo.z());
  }
  return out;
}

Box3 BoundingBoxInFrame(const Box3& box_B, const RigidTransform& X_AB) {
  if (box_B.IsEmpty()) return box_B;
  // Center and half extents: |R| h is the exact half extent of the rotated box.
  const Eigen::Vector3d c = X_AB * box_B.Center();
  const Eigen::Vector3d h = X_AB.rotation().cwiseAbs() * box_B.HalfSize();
  return Box3::Around(c, h);
}

bool AxesAligned(const Eigen::Matrix3d& R, double tolerance) {
  for (int c = 0; c < 3; ++c) {
    int ones = 0;
    for (int r = 0; r < 3; ++r) {
      const double a = std::abs(R(r, c));
      if (a > 1 - tolerance) {
        ++ones;
      } else if (a > tolerance) {
        return false;
      }
    }
    if (ones != 1) return false;
  }
  return true;
}

// --- box sets ---

template <int D>
BoxN<D> RegularIntersect(const BoxN<D>& a, const BoxN<D>& b) {
  BoxN<D> c = a.Intersect(b);
  if (c.IsEmpty()) return c;
  for (int k = 0; k < D; ++k) {
    if (c.lo[k] == c.hi[k] && a.lo[k] < a.hi[k] && b.lo[k] < b.hi[k]) return BoxN<D>::Empty();
  }
  return c;
}

template <int D>
std::vector<BoxN<D>> SubtractBox(const BoxN<D>& a, const BoxN<D>& b, bool keep_faces) {
  if (a.IsEmpty()) return {};
  if (b.IsEmpty()) return {a};
  // Only b's relative interior is removed: along an axis where b is flat, a must be flat at the
  // same coordinate (a lies in b's plane); along the others b's open interval must meet a.
  for (int k = 0; k < D; ++k) {
    if (b.lo[k] == b.hi[k]) {
      if (!(a.lo[k] == a.hi[k] && a.lo[k] == b.lo[k])) return {a};
    } else if (!(b.lo[k] < a.hi[k] && b.hi[k] > a.lo[k])) {
      return {a};
    }
  }
  std::vector<BoxN<D>> out;
  BoxN<D> rest = a;
  for (int k = 0; k < D; ++k) {
    if (b.lo[k] == b.hi[k]) continue;
    if (rest.lo[k] < b.lo[k] || (keep_faces && rest.lo[k] == b.lo[k] && rest.lo[k] < rest.hi[k])) {
      BoxN<D> piece = rest;
      piece.hi[k] = b.lo[k];
      out.push_back(piece);
      rest.lo[k] = b.lo[k];
    }
    if (rest.hi[k] > b.hi[k] || (keep_faces && rest.hi[k] == b.hi[k] && rest.lo[k] < rest.hi[k])) {
      BoxN<D> piece = rest;
      piece.lo[k] = b.hi[k];
      out.push_back(piece);
      rest.hi[k] = b.hi[k];
    }
  }
  return out;  // `rest` (less its faces) lies inside b
}

template <int D>
BoxSetN<D>::BoxSetN(const Box& box) {
  if (!box.IsEmpty()) boxes_.push_back(box);
}

template <int D>
BoxSetN<D> BoxSetN<D>::FromBoxes(const std::vector<Box>& boxes) {
  BoxSetN out;
  for (const Box& b : boxes) out.AddDisjoint(b);
  out.Simplify();
  return out;
}

template <int D>
void BoxSetN<D>::AddDisjoint(const Box& b) {
  if (b.IsEmpty()) return;
  std::vector<Box> pieces{b};
  for (const Box& a : boxes_) {
    std::vector<Box> next;
    for (const Box& p : pieces) {
      // A flat piece lying inside (or on) a full box of the set adds nothing.
      if (p.Dimension() < D && a.Contains(p)) continue;
      if (!a.Overlaps(p)) {
        next.push_back(p);
        continue;
      }
      for (const Box& q : SubtractBox(p, a, false)) next.push_back(q);
    }
    pieces = std::move(next);
    if (pieces.empty()) return;
  }
  boxes_.insert(boxes_.end(), pieces.begin(), pieces.end());
}

template <int D>
bool BoxSetN<D>::Contains(const Vec& p, double tolerance) const {
  for (const Box& b : boxes_) {
    if (b.Contains(p, tolerance)) return true;
  }
  return false;
}

template <int D>
double BoxSetN<D>::Volume() const {
  double v = 0;
  for (const Box& b : boxes_) v += b.Volume();
  return v;
}

template <int D>
typename BoxSetN<D>::Box BoxSetN<D>::Bounds() const {
  Box out;
  for (const Box& b : boxes_) out = out.Hull(b);
  return out;
}

template <int D>
int BoxSetN<D>::Dimension() const {
  int d = -1;
  for (const Box& b : boxes_) d = std::max(d, b.Dimension());
  return d;
}

template <int D>
BoxSetN<D> BoxSetN<D>::Union(const BoxSetN& other) const {
  // this + (other \ this): the added pieces share no interior with this.
  BoxSetN out = *this;
  for (const Box& b : other.boxes_) out.AddDisjoint(b);
  out.Simplify();
  return out;
}

template <int D>
BoxSetN<D> BoxSetN<D>::Intersect(const BoxSetN& other) const {
  BoxSetN out;
  for (const Box& a : boxes_) {
    for (const Box& b : other.boxes_) {
      Box c = RegularIntersect(a, b);
      if (!c.IsEmpty()) out.boxes_.push_back(c);
    }
  }
  // Flat boxes of both sets may give the same flat piece twice, or one on another's face.
  if (Dimension() < D || other.Dimension() < D) out.DropRedundantFlats();
  out.Simplify();
  return out;
}

template <int D>
void BoxSetN<D>::DropRedundantFlats() {
  std::vector<Box> kept;
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const Box& b = boxes_[i];
    bool redundant = false;
    if (b.Dimension() < D) {
      for (std::size_t j = 0; j < boxes_.size() && !redundant; ++j) {
        if (i == j) continue;
        const Box& o = boxes_[j];
        // Inside a box of higher dimension, or a repeat of an earlier one.
        redundant =
            o.Contains(b) && (o.Dimension() > b.Dimension() || (o == b && j < i) || !(o == b));
      }
    }
    if (!redundant) kept.push_back(b);
  }
  boxes_ = std::move(kept);
}

template <int D>
BoxSetN<D> BoxSetN<D>::Subtract(const BoxSetN& other) const {
  return Difference(other, false);
}

template <int D>
BoxSetN<D> BoxSetN<D>::SubtractOpen(const BoxSetN& other) const {
  return Difference(other, true);
}

template <int D>
BoxSetN<D> BoxSetN<D>::Difference(const BoxSetN& other, bool keep_faces) const {
  std::vector<Box> pieces = boxes_;
  for (const Box& b : other.boxes_) {
    std::vector<Box> next;
    for (const Box& p : pieces) {
      for (const Box& q : SubtractBox(p, b, keep_faces)) next.push_back(q);
    }
    pieces = std::move(next);
  }
  BoxSetN out;
  out.boxes_ = std::move(pieces);
  if (keep_faces) out.DropRedundantFlats();  // faces may repeat
  out.Simplify();
  return out;
}

template <int D>
BoxSetN<D> BoxSetN<D>::Map(const std::function<Box(const Box&)>& f) const {
  std::vector<Box> mapped;
  for (const Box& b : boxes_) {
    Box m = f(b);
    if (!m.IsEmpty()) mapped.push_back(m);
  }
  return FromBoxes(mapped);
}

template <int D>
BoxSetN<D> BoxSetN<D>::ErodedEach(const Box& r) const {
  // q + r within a box b:  q in [b.lo - r.lo, b.hi - r.hi].
  return Map([&](const Box& b) { return Box(b.lo - r.lo, b.hi - r.hi); });
}

template <int D>
BoxSetN<D> BoxSetN<D>::Plus(const Box& r) const {
  return Map([&](const Box& b) { return b.Plus(r); });
}

template <int D>
BoxSetN<D> BoxSetN<D>::AtLeast(const Vec& size) const {
  BoxSetN out;
  for (const Box& b : boxes_) {
    if ((b.Size().array() >= size.array()).all()) out.boxes_.push_back(b);
  }
  return out;
}

template <int D>
void BoxSetN<D>::Simplify() {
  // Boxes with the same bounds on every axis but k that meet along k form one box. One sorted
  // pass per axis, repeated while anything merges.
  bool merged = true;
  while (merged && boxes_.size() > 1) {
    merged = false;
    for (int k = 0; k < D; ++k) {
      auto key_less = [k](const Box& a, const Box& b) {
        for (int j = 0; j < D; ++j) {
          if (j == k) continue;
          if (a.lo[j] != b.lo[j]) return a.lo[j] < b.lo[j];
          if (a.hi[j] != b.hi[j]) return a.hi[j] < b.hi[j];
        }
        if (a.lo[k] != b.lo[k]) return a.lo[k] < b.lo[k];
        return a.hi[k] < b.hi[k];
      };
      auto same_key = [k](const Box& a, const Box& b) {
        for (int j = 0; j < D; ++j) {
          if (j != k && (a.lo[j] != b.lo[j] || a.hi[j] != b.hi[j])) return false;
        }
        return true;
      };
      std::sort(boxes_.begin(), boxes_.end(), key_less);
      std::vector<Box> out;
      out.reserve(boxes_.size());
      for (const Box& b : boxes_) {
        if (!out.empty() && same_key(out.back(), b) && b.lo[k] <= out.back().hi[k]) {
          if (b.hi[k] > out.back().hi[k]) out.back().hi[k] = b.hi[k];
          merged = true;
          continue;
        }
        out.push_back(b);
      }
      boxes_ = std::move(out);
    }
  }
}

template <int D>
std::string BoxSetN<D>::ToString() const {
  if (boxes_.empty()) return "empty";
  std::string out;
  for (const Box& b : boxes_) out += (out.empty() ? "" : "; ") + b.ToString();
  return out;
}

template class BoxSetN<2>;
template class BoxSetN<3>;
template std::vector<Box2> SubtractBox(const Box2&, const Box2&, bool);
template std::vector<Box3> SubtractBox(const Box3&, const Box3&, bool);
template Box2 RegularIntersect(const Box2&, const Box2&);
template Box3 RegularIntersect(const Box3&, const Box3&);

}  // namespace lama::spatial
