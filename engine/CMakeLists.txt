lama_library(lama_common SOURCES common/error.cc common/atomic_file.cc)

lama_library(lama_geometry
  SOURCES geometry/rigid_transform.cc geometry/primitive.cc geometry/feature.cc geometry/part.cc
  DEPS lama_common Eigen3::Eigen)

lama_library(lama_constraints
  SOURCES constraints/placement.cc
  DEPS lama_geometry lama_reader)

lama_library(lama_model
  SOURCES model/yaml_io.cc model/scene_model.cc model/robot_model.cc model/scene_loader.cc
          model/robot_loader.cc model/scenario_loader.cc
  DEPS lama_geometry lama_constraints lama_reader yaml-cpp fmt::fmt)

# Constraints evaluated on actual poses (goal checks); needs the scene model.
lama_library(lama_goal SOURCES constraints/goal.cc DEPS lama_model fmt::fmt)

# The Bullet world (issue #3): the only module that includes Bullet (double precision).
lama_library(lama_physics
  SOURCES physics/convex_polyhedron.cc physics/part_pieces.cc physics/collision_hooks.cc
          physics/cylinder_face_collision.cc physics/compound_pair_collision.cc
          physics/grip_constraint.cc physics/grown_shapes.cc
          physics/chamfered_cylinder_shape.cc physics/packed_solver.cc
          physics/physics_world.cc
  DEPS lama_model
  PRIVATE_DEPS PkgConfig::BULLET64)
set_source_files_properties(physics/grown_shapes.cc PROPERTIES COMPILE_OPTIONS
  "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
# Spatial modeling (issue #5): ranges, box sets, convex clipping, INTERSECTION with a
# bounding-volume tree, swept and interaction volumes, FINDSPACE (thesis III.3, IV.1, IV.7, A2).
lama_library(lama_spatial
  SOURCES spatial/interval.cc spatial/angle_set.cc spatial/box_set.cc spatial/convex_polyhedron.cc
          spatial/bvh.cc spatial/world.cc spatial/intersection.cc spatial/planar_hull.cc
          spatial/cylindrical.cc spatial/swept_volume.cc spatial/interaction_volume.cc
          spatial/aligned_cover.cc spatial/findspace.cc spatial/contacts.cc
          spatial/placement_check.cc
  DEPS lama_model fmt::fmt)

# Constraints turned into position and orientation ranges (issue #5, thesis III.2-III.5).
lama_library(lama_constraint_ranges
  SOURCES constraints/constraint_expr.cc constraints/orientation_range.cc constraints/repertoire.cc
          constraints/range_solver.cc
  DEPS lama_spatial lama_reader fmt::fmt)
