#pragma once
// Convex polyhedra with exact clipping: the primitives of the spatial model (cuboids and the
// n-gon prisms of cylinders, thesis II.2.1 and IV.1: "we will only deal with the intersections of
// polyhedra"), their intersections, and the convex pieces of a solid minus a hole.
//
// A polyhedron is kept as vertices and faces (each a plane and a loop of vertex indices,
// counter-clockwise seen from outside), all in one frame; name the frame in the variable
// (`poly_W`). Clipping by a half-space is exact up to floating point: it is Sutherland-Hodgman on
// every face plus the cap polygon on the cutting plane. Results that keep no volume (a polyhedron
// touching the plane from outside, a face) are empty: the operations are regularized, so objects
// that only touch do not intersect.

#include <Eigen/Core>
#include <vector>

#include "engine/geometry/primitive.h"
#include "engine/geometry/rigid_transform.h"
#include "engine/spatial/box.h"

namespace lama::spatial {

// How a cylinder's polygon relates to its circle: kOuter circumscribes it (faces tangent to the
// circle: the prism contains the solid), kInner is inscribed (vertices on the circle: the prism
// lies inside). Solids use kOuter and holes kInner, so that material = solid - hole always
// contains the true material and INTERSECTION never misses a collision.
enum class PolygonFit { kOuter, kInner };

struct PolyFace {
  Plane plane;            // outward: points x of the solid have normal . x <= offset
  std::vector<int> loop;  // vertex indices, counter-clockwise seen from outside
};

class ConvexPolyhedron {
 public:
  ConvexPolyhedron() = default;

  // An aligned box of frame F, expressed in W (X_WF).
  static ConvexPolyhedron FromBox(const Box3& box_F, const RigidTransform& X_WF = {});
  // A right prism on a convex polygon (counter-clockwise, in F's xy plane) over z in `z`.
  static ConvexPolyhedron Prism(const std::vector<Eigen::Vector2d>& polygon_F, const Interval& z,
                                const RigidTransform& X_WF = {});
  // The polyhedral model of a primitive at X_WC (cylinders: the n-gon prism with `fit`).
  static ConvexPolyhedron FromPrimitive(const Primitive& primitive, const RigidTransform& X_WC,
                                        PolygonFit fit = PolygonFit::kOuter);
  // The intersection of half-spaces, which must lie within `bound`.
  static ConvexPolyhedron FromPlanes(const std::vector<Plane>& planes, const Box3& bound);
  // The smallest polyhedron with the given outward normals containing `points`: each face plane
  // supports the points (a k-DOP). It contains the convex hull of the points, and equals it when
  // the normals include every facet normal of the hull.
  static ConvexPolyhedron Enclosing(const std::vector<Eigen::Vector3d>& points,
                                    const std::vector<Eigen::Vector3d>& normals);

  bool IsEmpty() const { return faces_.size() < 4; }
  const std::vector<Eigen::Vector3d>& vertices() const { return vertices_; }
  const std::vector<PolyFace>& faces() const { return faces_; }
  std::vector<Plane> Planes() const;
  // Distinct directions of the edges (unit, up to sign).
  std::vector<Eigen::Vector3d> EdgeDirections() const;

  // The part with normal . x <= offset.
  ConvexPolyhedron Clipped(const Plane& half_space) const;
  // The same in place; false when nothing is left.
  bool Clip(const Plane& half_space);
  // The intersection with `other`, whose planes are first pushed out by `inflate` (inches;
  // negative shrinks it, so that faces merely touching give nothing).
  ConvexPolyhedron Intersect(const ConvexPolyhedron& other, double inflate = 0.0) const;
  // Convex pieces covering this minus the interior of `other` (at most one per face of `other`).
  std::vector<ConvexPolyhedron> Subtract(const ConvexPolyhedron& other) const;
  // The same polyhedron expressed in A, given X_AW (this is in W).
  ConvexPolyhedron Transformed(const RigidTransform& X_AW) const;

  double Volume() const;
  Eigen::Vector3d Centroid() const;  // of the vertices
  bool Contains(const Eigen::Vector3d& p, double tolerance = 0.0) const;
  Box3 BoundingBox() const;
  // Bounding box in frame G, given X_GW.
  Box3 BoundingBoxIn(const RigidTransform& X_GW) const;
  // Support function: max over the polyhedron of direction . x.
  double Support(const Eigen::Vector3d& direction) const;

 private:
  void Compact();  // drops vertices no face uses
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<PolyFace> faces_;
};

// The regular n-gon of a cylinder's polygonal model in its xy plane (counter-clockwise), with
// faces normal to 2*pi*k/n (docs/notation.md): apothem = radius (kOuter) or radius * cos(pi/n)
// (kInner).
std::vector<Eigen::Vector2d> CylinderPolygon(double radius, int sides, PolygonFit fit);

}  // namespace lama::spatial
