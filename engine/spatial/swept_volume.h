#pragma once
// Volumes swept out by motions (thesis IV.7.1): what the hand and the part it holds occupy along a
// path, to be intersected with the world for collision detection (IV.1.2, IV.7) and for contact
// histories of single-axis motions (V.2.2).
//
// Translations (IV.7.1.1). The thesis approximates the swept volume by a cuboid in the path frame
// (z along the motion) or, better, one whose cross-section is the minimum-area rectangle. Both are
// here (PathBox), but the volume used for intersecting is exact: the swept volume of a convex
// polyhedron under a translation is the convex hull of its start and end copies, whose faces are
// the polyhedron's own face planes and the planes through each edge parallel to the motion.
//
// Rotations (IV.7.1.2). A solid is described by annulus sections in a frame A whose z is the
// rotation axis (split in two when the axis passes through it, each half with its exact z range),
// each section's arc is extended by the rotation angle, and it is covered by convex prisms for
// intersecting (cylindrical.h). A cylinder spinning about its own axis sweeps itself.

#include <vector>

#include "engine/spatial/cylindrical.h"
#include "engine/spatial/framed_box.h"
#include "engine/spatial/world.h"

namespace lama::spatial {

// The exact volume swept by a convex polyhedron translated by d (both in W).
ConvexPolyhedron SweptByTranslation(const ConvexPolyhedron& poly_W, const Eigen::Vector3d& d_W);

// The path frame of IV.7.1.1: origin at `origin_W`, z along d, x and y perpendicular (chosen
// deterministically). d must not be zero.
RigidTransform PathFrame(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& d_W);

// The thesis's cuboid approximation of the volume swept by `points_W` (an object's vertices)
// translated by d: in the path frame at `origin_W`, the x-y bounds of the projected vertices and z
// from their minimum to their maximum plus |d|. With `minimum_area`, the frame's x and y are turned
// so that the cross-section is the minimum-area rectangle (Freeman & Shapira).
FramedBox PathBox(const std::vector<Eigen::Vector3d>& points_W, const Eigen::Vector3d& origin_W,
                  const Eigen::Vector3d& d_W, bool minimum_area = false);

// Every solid of `object` replaced by its exact sweep along d (labels prefixed "SWEPT ", `source`
// set). A cylinder moving along its axis stays a cylinder (longer), and a hole that runs through
// its solids along d is swept with them (the rod's small-end hole moving along the pin); other
// holes are dropped, which only makes the volume larger.
SpatialObject SweepTranslation(const SpatialObject& object, const Eigen::Vector3d& d_W);

// The annulus sections in A (X_WA: z is the axis) swept by the polyhedron rotating about A's z by
// `angle` (rad, either sign).
std::vector<AnnulusSection> SweptByRotation(const ConvexPolyhedron& poly_W,
                                            const RigidTransform& X_WA, double angle);

// Every solid of `object` replaced by convex prisms covering its sweep about A's z by `angle`
// (at most `max_arc` of arc each); holes are dropped.
SpatialObject SweepRotation(const SpatialObject& object, const RigidTransform& X_WA, double angle,
                            double max_arc = 0.39269908169872414);

}  // namespace lama::spatial
