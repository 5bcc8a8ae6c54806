#pragma once
// Triangle meshes of parts for drawing: the boundary of a part's solid components minus its holes
// (thesis II.2.2: holes are negative volumes), computed exactly on the polyhedral primitives.
//
// The thesis's display (Fig 1.6) draws holes as solids; here the hole is cut out, so a pin can be
// seen inside it once the renderer cuts the part open (renderer.h). A part is the union of its
// solid components minus the union of its holes. Every primitive is convex (a cuboid, or a right
// prism on a regular n-gon circumscribed about the cylinder as in engine/geometry/primitive.h), so
// the boundary is computed by clipping convex polygons against convex regions:
//   - the faces of each solid outside every other solid and outside every hole (outer surface),
//   - the faces of each hole inside some solid and outside every other hole, turned to face out of
//     the material (hole walls).
// Faces lying in the plane of another region's face are settled by their normals: a solid's face
// flush with a hole's face opens (a through-hole has no lid), faces of two touching solids that
// face each other vanish (no inner walls), and coplanar overlapping faces are kept once. The result
// is a closed surface for any part the scene loader accepts.
//
// Cylinders are drawn with many sides (`sides`, 64 by default) even though spatial modeling uses
// octagons; their normals are the true cylinder's, so they shade smoothly.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "engine/geometry/part.h"
#include "engine/geometry/primitive.h"
#include "engine/geometry/rigid_transform.h"

namespace lama::render {

inline constexpr int kDefaultCylinderSides = 64;

// Linear RGB in [0, 1].
using Color3 = std::array<float, 3>;

// A triangle list: three consecutive vertices per triangle, counter-clockwise seen from outside.
struct Mesh {
  std::vector<float> positions;  // x y z per vertex, in the mesh's frame (inches)
  std::vector<float> normals;    // unit outward normal per vertex
  std::vector<float> colors;     // r g b per vertex

  std::size_t vertex_count() const { return positions.size() / 3; }
  std::size_t triangle_count() const { return positions.size() / 9; }
  void AddVertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Color3& c);
  void Append(const Mesh& other);
};

// Enclosed volume (cubic inches) by the divergence theorem.
double SignedVolume(const Mesh& mesh);
// Sum of the triangles' area vectors (square inches); zero for a closed surface.
Eigen::Vector3d AreaVectorSum(const Mesh& mesh);

// The colors of a part's surfaces.
struct SurfaceColors {
  Color3 outer{0.8f, 0.8f, 0.8f};
  Color3 hole{0.6f, 0.6f, 0.6f};  // walls of holes
};

// The part's boundary in its frame P. `sides` >= 3.
Mesh BuildPartMesh(const Part& part, int sides, const SurfaceColors& colors);

// A single solid primitive (holes are drawn as solids here) placed at X_FC in the mesh frame F.
Mesh BuildPrimitiveMesh(const Primitive& primitive, const RigidTransform& X_FC, int sides,
                        const Color3& color);
inline Mesh BuildBoxMesh(const Eigen::Vector3d& size, const RigidTransform& X_FC,
                         const Color3& color) {
  return BuildPrimitiveMesh(Primitive::Cuboid(size.x(), size.y(), size.z()), X_FC, 4, color);
}

}  // namespace lama::render
