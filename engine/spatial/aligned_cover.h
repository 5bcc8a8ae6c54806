#pragma once
// Convex polyhedra approximated by boxes aligned with a frame F, from outside or from inside: the
// thesis's "approximating an object not aligned with the coordinate axis by a series of aligned
// cuboids" (Appendix 2.2, Fig A1.3). FINDSPACE and the constraint ranges work with aligned boxes;
// these turn exact intersection pieces (and non-aligned regions) into them without losing
// soundness: an outer cover contains the polyhedron, an inner cover lies inside it.
//
// Both slice the polyhedron into columns along F's x and y (at most `max_columns` per axis, no
// narrower than `resolution`): the outer cover takes each column's exact z extent, the inner one
// the z range over which the whole column cross-section is inside. A polyhedron whose faces are
// all normal to F's axes is its own bounding box and is returned whole.

#include "engine/spatial/box_set.h"
#include "engine/spatial/convex_polyhedron.h"

namespace lama::spatial {

struct CoverOptions {
  double resolution = 0.01;  // in: the thinnest column
  int max_columns = 16;      // per axis
};

// Whether every face normal of the polyhedron (in W) is along an axis of F.
bool AlignedWith(const ConvexPolyhedron& poly_W, const RigidTransform& X_WF);

// Boxes in F whose union contains the polyhedron (given in W).
BoxSet3 OuterCover(const ConvexPolyhedron& poly_W, const RigidTransform& X_WF,
                   const CoverOptions& options = {});
// Boxes in F whose union lies inside the polyhedron.
BoxSet3 InnerCover(const ConvexPolyhedron& poly_W, const RigidTransform& X_WF,
                   const CoverOptions& options = {});

}  // namespace lama::spatial
