#pragma once
// Convex polyhedra as lists of faces, clipped by half-spaces: the geometry behind decomposing a
// solid with holes into convex pieces for the physics (thesis II.2.2: holes are negative volumes).
//
// A polyhedron is the intersection of half-spaces n . x <= d; each face keeps the plane it lies on,
// its vertex loop (counter-clockwise seen from outside) and an integer tag saying where the face
// came from, so that a piece's faces can be traced back to the host's surface, a hole's surface or
// an internal cut. Bullet-free; units are whatever the caller uses (inches in LAMA).

#include <Eigen/Core>
#include <vector>

namespace lama::physics {

struct PolyFace {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // outward unit normal
  double offset = 0.0;                                // normal . x = offset on the face
  std::vector<Eigen::Vector3d> loop;                  // counter-clockwise seen from outside
  int tag = -1;
};

class ConvexPolyhedron {
 public:
  ConvexPolyhedron() = default;

  // The axis-aligned box [lo, hi]; every face carries `tag`.
  static ConvexPolyhedron Box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int tag);

  // The intersection with the half-space normal . x <= offset (`normal` need not be unit). The new
  // face, if any, carries `tag`. Tolerance `eps` decides which vertices lie on the plane.
  ConvexPolyhedron Clipped(const Eigen::Vector3d& normal, double offset, int tag,
                           double eps = 1e-11) const;

  bool empty() const { return faces_.size() < 4; }
  const std::vector<PolyFace>& faces() const { return faces_; }
  // Distinct vertices.
  std::vector<Eigen::Vector3d> Vertices() const;
  Eigen::Vector3d Centroid() const;  // of the vertices
  double Volume() const;
  // Largest distance from `p` inside the polyhedron to its faces' planes (the inradius about p).
  double MinFaceDistance(const Eigen::Vector3d& p) const;

 private:
  std::vector<PolyFace> faces_;
};

// The polyhedron bounded by the given half-spaces (n . x <= d), clipped from a box that must
// contain it. Empty when they enclose no volume.
struct HalfSpace {
  Eigen::Vector3d normal;
  double offset = 0.0;
  int tag = -1;
};
ConvexPolyhedron FromHalfSpaces(const std::vector<HalfSpace>& planes, const Eigen::Vector3d& lo,
                                const Eigen::Vector3d& hi);

}  // namespace lama::physics
