// Constraint ranges (thesis III.2-III.5): the thesis's examples, and sampled poses of every range
// checked against the constraints' definitions.

#include "engine/constraints/range_solver.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "engine/common/error.h"
#include "engine/common/units.h"
#include "engine/constraints/goal.h"
#include "engine/constraints/placement.h"
#include "engine/model/loader.h"
#include "tests/constraints/range_checks.h"

namespace lama::constraints {
namespace {

using spatial::Box3;
using testing::FacesOverlap;
using testing::SamplePoses;

sexpr::Node Read(const std::string& text) {
  return sexpr::ReadOne(text, sexpr::TextOrigin{"test", 1, 1, {}});
}

RangeSet Solve(const SceneModel& scene, const std::string& part,
               const std::vector<std::string>& texts, SolveOptions options = {}) {
  const ConstraintScene cs =
      MakeConstraintScene(scene, spatial::NominalScenePoses(scene), scene.FindPart(part));
  std::vector<sexpr::Node> forms;
  for (const std::string& t : texts) forms.push_back(Read(t));
  return SolveRanges(forms, cs, options);
}

// Whether the part at X_WP certainly shares volume with something else in the scene: its solids'
// inscribed polyhedra (inside the true solids) meet the scene's model. The ranges treat a cylinder
// turning about its own axis as the true cylinder, so the circumscribed prism, turned, may poke
// out where the true part does not.
bool Collides(const SceneModel& scene, const std::string& part, const RigidTransform& X_WP) {
  spatial::WorldOptions wo;
  const int index = scene.FindPart(part);
  wo.exclude_parts = {index};
  const spatial::SpatialWorld world =
      spatial::BuildSceneWorld(scene, spatial::NominalScenePoses(scene), wo);
  spatial::SpatialObject obj = spatial::PartObject(scene.part(index), X_WP, index);
  for (spatial::Solid& s : obj.solids) {
    const Component& c = scene.part(index).component(s.component);
    s.poly_W = spatial::ConvexPolyhedron::FromPrimitive(c.primitive, X_WP * c.X_PC,
                                                        spatial::PolygonFit::kInner);
    s.aabb_W = s.poly_W.BoundingBox();
  }
  return !spatial::Intersect(world, obj).empty();
}

bool AnyContains(const RangeSet& r, const Eigen::Vector3d& p_B, double tol = 1e-9) {
  for (const PoseRange& range : r.ranges) {
    if (range.all_B.Contains(p_B, tol)) return true;
  }
  return false;
}

// --- Fig 3.2 ---

const char* kBlocks = R"(
lama: scene
materials: {steel: {density: 7.8}}
parts:
  - name: A
    material: steel
    components: [{name: A, type: cuboid, size: [0.4, 0.6, 0.8]}]
  - name: B
    material: steel
    components: [{name: B, type: cuboid, size: [1.0, 1.2, 1.4]}]
placements:
  - part: B
    pose: {position: [0.5, -0.5, 2], angles: [0, 0, 30 deg]}
)";

TEST(Figure3_2, AgainstFillsARowAndPutsTheCenterOnTheConstraintPlane) {
  // (AGAINST (A LEFT) (B FRONT)): A's y axis is B's -x axis, and A's center lies on the plane
  // x_B = (1.0 + 0.6) / 2, half the sum of the two sizes along B's x (III.2.3).
  const SceneModel scene = LoadSceneText(kBlocks, "blocks.yaml");
  const RangeSet r = Solve(scene, "A", {"(AGAINST (A LEFT) (B FRONT))"});
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.ranges.size(), 1u);
  const PoseRange& range = r.ranges[0];
  const RigidTransform X_WB =
      spatial::NominalScenePoses(scene).X_WP[static_cast<std::size_t>(scene.FindPart("B"))];
  EXPECT_TRUE(range.X_WB.IsApprox(X_WB, 1e-12));  // the base frame is B's (III.2.5)
  // The y row of A's AT array is filled with B's -x, for every turn of the range.
  const DirectionSet y = DirectionsOf(range.orientation, Eigen::Vector3d::UnitY());
  ASSERT_EQ(y.kind, DirectionSet::Kind::kFixed);
  EXPECT_LT((X_WB.rotation().transpose() * y.dir_W + Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_FALSE(range.orientation.IsFixed());  // A may turn about the constraint plane's normal
  for (const Box3& b : range.all_B.boxes()) {
    EXPECT_DOUBLE_EQ(b.lo.x(), 0.8);
    EXPECT_DOUBLE_EQ(b.hi.x(), 0.8);
  }
  // Every sampled pose of the range satisfies AGAINST: coplanar, opposed, overlapping faces.
  const Feature left =
      *GetFeature(scene.part(scene.FindPart("A")).component(0).primitive, FeatureKind::kLeft);
  const Feature front =
      *GetFeature(scene.part(scene.FindPart("B")).component(0).primitive, FeatureKind::kFront);
  PlacementConstraint pc;
  pc.relation = PlacementRelation::kAgainst;
  pc.related = left;
  pc.base = front;
  std::mt19937 rng(1);
  for (const testing::SampledPose& s : SamplePoses(range, range.all_B, rng, 300)) {
    const RigidTransform X_BA = X_WB.inverse() * s.X_WO;
    EXPECT_TRUE(SatisfiesPlacement(pc, X_BA, 1e-9));
    EXPECT_TRUE(FacesOverlap(left, X_BA * left.X_CF, front, front.X_CF)) << s.p_B.transpose();
    EXPECT_FALSE(Collides(scene, "A", s.X_WO));
  }
  // The placement solver's answer (turn completed towards the hint) is one of the range's poses.
  const PlacementResult placed = SolvePlacement({pc});
  ASSERT_TRUE(placed.ok);
  EXPECT_TRUE(AnyContains(r, placed.X_BO.translation()));
}

TEST(Figure3_2, ASecondPerpendicularConstraintFixesTheTurn) {
  const SceneModel scene = LoadSceneText(kBlocks, "blocks.yaml");
  const RangeSet r =
      Solve(scene, "A", {"(AGAINST (A LEFT) (B FRONT))", "(ALIGNED+ (A TOP) (B TOP))"});
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.ranges.size(), 1u);
  EXPECT_TRUE(r.ranges[0].orientation.IsFixed());
  // Two perpendicular constraint planes: a line along B's y at x = 0.8, z = 0.7 - 0.4.
  for (const Box3& b : r.ranges[0].all_B.boxes()) {
    EXPECT_NEAR(b.lo.x(), 0.8, 1e-12);
    EXPECT_NEAR(b.lo.z(), 0.3, 1e-12);
    EXPECT_NEAR(b.hi.z(), 0.3, 1e-12);
  }
  // Fixed and aligned: the overlap is exact, |y| <= 0.6 + 0.2.
  EXPECT_NEAR(r.ranges[0].all_B.Bounds().hi.y(), 0.8, 1e-12);
  EXPECT_NEAR(r.ranges[0].all_B.Bounds().lo.y(), -0.8, 1e-12);
  // Conflicting constraints say which one conflicts.
  const RangeSet bad =
      Solve(scene, "A", {"(AGAINST (A LEFT) (B FRONT))", "(AGAINST (A LEFT) (B TOP))"});
  EXPECT_EQ(bad.status, RangeStatus::kEmpty);
  EXPECT_NE(bad.message.find("conflicts"), std::string::npos) << bad.message;
  EXPECT_EQ(bad.where.file, "test");
}

// --- II.3: the rod built from constraints ---

const char* kRodParts = R"(
lama: scene
materials: {aluminium: {density: 2.7}}
parts:
  - name: BAR
    material: aluminium
    components: [{name: BAR, type: cuboid, size: [0.2, 0.2, 0.62]}]
  - name: SHAFT-END
    material: aluminium
    components:
      - {name: SHAFT-END-CYL, type: cylinder, radius: 0.156, length: 0.114}
      - {name: SHAFT-END-HOLE, type: cylinder-hole, radius: 0.089, length: 0.114, link: {to: SHAFT-END-CYL}}
placements:
  - part: BAR
    pose: {position: [0, 0, 2]}
)";

TEST(RodFromConstraints, II3sConstraintsGiveTheLinkOffsetAndAngles) {
  // (AGAINST (SHAFT-END-CYL SIDE) (BAR TOP)) and (ALIGNED (SHAFT-END-CYL TOP) (BAR FRONT)) are
  // II.3's (LINK SHAFT-END-CYL BAR (OFFSET 0 0 0.466) (ANGLES 0 pi/2 0)).
  const SceneModel scene = LoadSceneText(kRodParts, "rod.yaml");
  const RangeSet r = Solve(scene, "SHAFT-END",
                           {"(AGAINST (SHAFT-END SHAFT-END-CYL SIDE) (BAR TOP))",
                            "(ALIGNED (SHAFT-END SHAFT-END-CYL TOP) (BAR FRONT))"});
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.ranges.size(), 1u);
  const PoseRange& range = r.ranges[0];
  // The axis is the bar's x; the cylinder may spin about it (III.2.5).
  const DirectionSet axis = DirectionsOf(range.orientation, Eigen::Vector3d::UnitZ());
  ASSERT_EQ(axis.kind, DirectionSet::Kind::kFixed);
  EXPECT_LT((axis.dir_W - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  // The center on the plane z_bar = 0.31 + 0.156 = 0.466, where the LINK puts it.
  const Eigen::Vector3d link(0, 0, 0.466);
  EXPECT_TRUE(range.all_B.Contains(link, 1e-12));
  for (const Box3& b : range.all_B.boxes()) EXPECT_NEAR(b.lo.z(), 0.466, 1e-12);
  // And LINK's orientation is one of the range's.
  const Eigen::Matrix3d R_link = RotationFromAngles(0, kPi / 2, 0);
  bool found = false;
  for (int k = 0; k < 360; ++k) {
    const double t = 2 * kPi * k / 360;
    if (range.orientation.theta.Contains(t) &&
        (range.orientation.Rotation(t) - R_link).norm() < 1e-9)
      found = true;
  }
  EXPECT_TRUE(found);
  // The overlap of the side's contact line (0.114 long, along x) with the bar's 0.2 x 0.2 top is
  // exact: x within 0.1 + 0.057, y within 0.1.
  EXPECT_NEAR(range.all_B.Bounds().hi.x(), 0.157, 1e-12);
  EXPECT_NEAR(range.all_B.Bounds().hi.y(), 0.1, 1e-12);
}

// --- FITS-IN, PARTLY ---

class PistonScene : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = LoadScene(std::string(LAMA_SOURCE_DIR) + "/scenes/piston_start.yaml");
  }
  SceneModel scene_;
};

TEST_F(PistonScene, PartlyFitsInGivesTheDepthRange) {
  const RangeSet r = Solve(scene_, "PIN", {"(PARTLY (FITS-IN [PIN] [PISTON PIN-HOLE]) 0.25)"});
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.ranges.size(), 2u);  // the pin may go in either way round (ALIGNED+ or ALIGNED-)
  const Part& pin = scene_.part(scene_.FindPart("PIN"));
  const Part& piston = scene_.part(scene_.FindPart("PISTON"));
  const double lp = pin.component(0).primitive.length;
  const double lh = piston.component(piston.FindComponent("PIN-HOLE")).primitive.length;
  const double clearance = piston.component(piston.FindComponent("PIN-HOLE")).primitive.radius -
                           pin.component(0).primitive.radius;
  std::vector<RigidTransform> poses = spatial::NominalScenePoses(scene_).X_WP;
  std::mt19937 rng(2);
  for (const PoseRange& range : r.ranges) {
    EXPECT_EQ(range.base, "PISTON PIN-HOLE");
    // Along the hole's axis: an overlap of at least 0.25 in.
    const Box3 b = range.all_B.Bounds();
    EXPECT_NEAR(b.hi.z(), (lp + lh) / 2 - 0.25, 1e-12);
    EXPECT_NEAR(b.lo.z(), -((lp + lh) / 2 - 0.25), 1e-12);
    EXPECT_NEAR(b.hi.x(), clearance / std::sqrt(2.0), 1e-12);
    EXPECT_NEAR(range.some_B.Bounds().hi.x(), clearance, 1e-12);
    // The goal evaluator agrees at sampled poses, and the pin shares no volume with the piston.
    for (const testing::SampledPose& s : SamplePoses(range, range.all_B, rng, 100)) {
      poses[static_cast<std::size_t>(scene_.FindPart("PIN"))] = s.X_WO;
      EXPECT_TRUE(
          EvaluateGoal(Read("(PARTLY (FITS-IN [PIN] [PISTON PIN-HOLE]) 0.25)"), scene_, poses).met);
      EXPECT_FALSE(Collides(scene_, "PIN", s.X_WO));
    }
  }
  // A depth range: between 0.2 and 0.3 in deep, two intervals (entering from either end).
  const RangeSet between =
      Solve(scene_, "PIN", {"(PARTLY (FITS-IN [PIN] [PISTON PIN-HOLE]) 0.2 0.3)"});
  ASSERT_TRUE(between.ok());
  const double s = (lp + lh) / 2;
  EXPECT_TRUE(between.ranges[0].all_B.Contains({0, 0, s - 0.25}, 1e-12));
  EXPECT_TRUE(between.ranges[0].all_B.Contains({0, 0, -(s - 0.25)}, 1e-12));
  EXPECT_FALSE(between.ranges[0].all_B.Contains({0, 0, 0}, 1e-12));
  for (const PoseRange& range : between.ranges) {
    for (const testing::SampledPose& p : SamplePoses(range, range.all_B, rng, 50)) {
      poses[static_cast<std::size_t>(scene_.FindPart("PIN"))] = p.X_WO;
      EXPECT_TRUE(
          EvaluateGoal(Read("(PARTLY (FITS-IN [PIN] [PISTON PIN-HOLE]) 0.2 0.3)"), scene_, poses)
              .met);
    }
  }
  // Centered the pin is 0.55 in deep: not within 0.2 to 0.3.
  poses[static_cast<std::size_t>(scene_.FindPart("PIN"))] =
      between.ranges[0].Pose(Eigen::Vector3d::Zero());
  EXPECT_FALSE(
      EvaluateGoal(Read("(PARTLY (FITS-IN [PIN] [PISTON PIN-HOLE]) 0.2 0.3)"), scene_, poses).met);
  // Fully in (FITS-IN): the shorter pin within the hole, |z| <= (lh - lp) / 2.
  const RangeSet full = Solve(scene_, "PIN", {"(FITS-IN [PIN] [PISTON PIN-HOLE])"});
  ASSERT_TRUE(full.ok());
  EXPECT_NEAR(full.ranges[0].all_B.Bounds().hi.z(), (lh - lp) / 2, 1e-12);
  // Deeper than the pin is long: nothing.
  const RangeSet deep = Solve(scene_, "PIN", {"(PARTLY (FITS-IN [PIN] [PISTON PIN-HOLE]) 0.7)"});
  EXPECT_EQ(deep.status, RangeStatus::kEmpty);
}

TEST_F(PistonScene, AlmostWidensTheRanges) {
  // ALMOST on AGAINST: a distance, the gap may be up to 0.01 in.
  const RangeSet gap =
      Solve(scene_, "PISTON", {"(ALMOST (AGAINST (PISTON BODY TOP) (TABLE TOP)) 0.01)"});
  ASSERT_TRUE(gap.ok()) << gap.message;
  const Box3 b = gap.ranges[0].all_B.Bounds();
  EXPECT_NEAR(b.lo.z(), 0.275, 1e-12);
  EXPECT_NEAR(b.hi.z(), 0.285, 1e-12);
  // ALMOST on FACING: an angle, the axis within 5 degrees.
  const RangeSet facing =
      Solve(scene_, "PISTON", {"(ALMOST (FACING+ ([PISTON] TOP) DOWN) (DEGREE 5))"});
  ASSERT_TRUE(facing.ok()) << facing.message;
  EXPECT_NEAR(facing.ranges[0].orientation.tilt, Degrees(5), 1e-12);
  // ALMOST on the second axis: the turn is fixed within +-3 degrees.
  const RangeSet turn =
      Solve(scene_, "PISTON",
            {"(AGAINST (PISTON BODY TOP) (TABLE TOP))",
             "(ALMOST (FACING+ (PISTON PIN-HOLE TOP) (TABLE FRONT)) (DEGREE 3))"});
  ASSERT_TRUE(turn.ok()) << turn.message;
  const spatial::AngleSet& theta = turn.ranges[0].orientation.theta;
  EXPECT_NEAR(theta.Measure(), Degrees(6), 1e-9);
  const Eigen::Vector3d hole_axis =
      turn.ranges[0].orientation.Rotation(theta.Arcs()[0].start) *
      scene_.part(scene_.FindPart("PISTON")).component(1).X_PC.rotation().col(2);
  EXPECT_NEAR(std::acos(hole_axis.x()), Degrees(3), 1e-9);
}

TEST_F(PistonScene, NoSharedVolumeRemovesPositionsThroughINTERSECTION) {
  const RangeSet r = Solve(scene_, "PISTON", {"(AGAINST (PISTON BODY TOP) (TABLE TOP))"});
  ASSERT_TRUE(r.ok());
  EXPECT_GT(r.stats.queries, 0);
  const Eigen::Vector3d pin = spatial::NominalScenePoses(scene_)
                                  .X_WP[static_cast<std::size_t>(scene_.FindPart("PIN"))]
                                  .translation();
  // On the pin: removed; the loader's place for the piston: kept.
  EXPECT_FALSE(AnyContains(r, {pin.x(), pin.y(), 0.275}));
  EXPECT_TRUE(AnyContains(r, {1.0, -1.5, 0.275}));
  // Sampled poses share no volume with anything and rest on the table.
  std::mt19937 rng(3);
  for (const testing::SampledPose& s : SamplePoses(r.ranges[0], r.ranges[0].all_B, rng, 200)) {
    EXPECT_FALSE(Collides(scene_, "PISTON", s.X_WO)) << s.p_B.transpose();
  }
  // With the check off, the piston may sit on the pin.
  SolveOptions off;
  off.avoid_collisions = false;
  EXPECT_TRUE(AnyContains(Solve(scene_, "PISTON", {"(AGAINST (PISTON BODY TOP) (TABLE TOP))"}, off),
                          {pin.x(), pin.y(), 0.275}));
}

TEST_F(PistonScene, AnUnfixedOrientationThatSweepsIntoTheTableIsReported) {
  // The rod on its small end's side may spin about that cylinder's axis, which swings the bar
  // through the table: no position is valid for every orientation, and the message says why.
  const RangeSet r = Solve(scene_, "ROD", {"(AGAINST (ROD PIN-END-CYL SIDE) (TABLE TOP))"});
  EXPECT_EQ(r.status, RangeStatus::kEmpty);
  EXPECT_NE(r.message.find("orientation is not fixed"), std::string::npos) << r.message;
  // Standing upright, it has places (the loader's among them).
  const RangeSet up =
      Solve(scene_, "ROD",
            {"(AGAINST (ROD PIN-END-CYL SIDE) (TABLE TOP))", "(FACING+ (ROD BAR TOP) UP)"});
  ASSERT_TRUE(up.ok()) << up.message;
  EXPECT_NEAR(up.ranges[0].all_B.Bounds().lo.z(), 0.134 + 0.444, 1e-12);
}

// --- Spatial relations, BETWEEN, NOT, OR ---

TEST_F(PistonScene, RelationsCompareExtremesAlongTheTablesAxes) {
  SolveOptions off;
  off.avoid_collisions = false;
  // The piston (radius 0.2945, turning freely about its axis) wholly left of (+y) the pin, whose
  // leftmost point is the pin's y + 0.0805.
  const double pin_y = spatial::NominalScenePoses(scene_)
                           .X_WP[static_cast<std::size_t>(scene_.FindPart("PIN"))]
                           .translation()
                           .y();
  const RangeSet left =
      Solve(scene_, "PISTON",
            {"(AGAINST (PISTON BODY TOP) (TABLE TOP))", "(LEFT-OF [PISTON] [PIN])"}, off);
  ASSERT_TRUE(left.ok()) << left.message;
  EXPECT_NEAR(left.ranges[0].all_B.Bounds().lo.y(), pin_y + 0.0805 + 0.2945, 1e-9);
  // Weak: its leftmost point left of the pin's leftmost.
  const RangeSet weak =
      Solve(scene_, "PISTON",
            {"(AGAINST (PISTON BODY TOP) (TABLE TOP))", "(WEAK-LEFT-OF [PISTON] [PIN])"}, off);
  EXPECT_NEAR(weak.ranges[0].all_B.Bounds().lo.y(), pin_y + 0.0805 - 0.2945, 1e-9);
  // Written with the piston second: (RIGHT-OF [PIN] [PISTON]) is the same as LEFT-OF.
  const RangeSet flipped =
      Solve(scene_, "PISTON",
            {"(AGAINST (PISTON BODY TOP) (TABLE TOP))", "(RIGHT-OF [PIN] [PISTON])"}, off);
  EXPECT_NEAR(flipped.ranges[0].all_B.Bounds().lo.y(), pin_y + 0.0805 + 0.2945, 1e-9);
  // NOT LEFT-OF: the complement (closed), y up to the same bound.
  const RangeSet not_left =
      Solve(scene_, "PISTON",
            {"(AGAINST (PISTON BODY TOP) (TABLE TOP))", "(NOT (LEFT-OF [PISTON] [PIN]))"}, off);
  ASSERT_TRUE(not_left.ok()) << not_left.message;
  EXPECT_NEAR(not_left.ranges[0].all_B.Bounds().hi.y(), pin_y + 0.0805 + 0.2945, 1e-9);
  // OR: the union of both sides.
  const RangeSet either = Solve(scene_, "PISTON",
                                {"(AGAINST (PISTON BODY TOP) (TABLE TOP))",
                                 "(OR (LEFT-OF [PISTON] [PIN]) (RIGHT-OF [PISTON] [PIN]))"},
                                off);
  ASSERT_TRUE(either.ok());
  EXPECT_EQ(either.ranges.size(), 2u);
  EXPECT_TRUE(AnyContains(either, {0, pin_y + 1, 0.275}));
  EXPECT_TRUE(AnyContains(either, {0, pin_y - 1, 0.275}));
  EXPECT_FALSE(AnyContains(either, {0, pin_y, 0.275}));
  // ABOVE the table's top: z of the lowest point above 0.
  const RangeSet above =
      Solve(scene_, "PIN", {"(ABOVE [PIN] TABLE)", "(FACING+ ([PIN] TOP) (TABLE FRONT))"}, off);
  ASSERT_TRUE(above.ok()) << above.message;
  EXPECT_NEAR(above.ranges[0].all_B.Bounds().lo.z(), 0.0805, 1e-9);
}

TEST_F(PistonScene, BetweenIsASlabAcrossTheSegment) {
  SolveOptions off;
  off.avoid_collisions = false;
  const RangeSet r = Solve(scene_, "PISTON",
                           {"(AGAINST (PISTON BODY TOP) (TABLE TOP))",
                            "(BETWEEN ([PISTON] CENTER) ([PIN] CENTER) ([ROD] CENTER))"},
                           off);
  ASSERT_TRUE(r.ok()) << r.message;
  const spatial::ScenePoses poses = spatial::NominalScenePoses(scene_);
  const Eigen::Vector3d a =
      poses.X_WP[static_cast<std::size_t>(scene_.FindPart("PIN"))].translation();
  const Eigen::Vector3d b =
      poses.X_WP[static_cast<std::size_t>(scene_.FindPart("ROD"))].translation();
  std::mt19937 rng(4);
  for (const testing::SampledPose& s : SamplePoses(r.ranges[0], r.ranges[0].all_B, rng, 300)) {
    const double t = (s.X_WO.translation() - a).dot(b - a) / (b - a).squaredNorm();
    EXPECT_GE(t, -1e-9);
    EXPECT_LE(t, 1 + 1e-9);
  }
}

TEST_F(PistonScene, FreeToMoveKeepsRoomAlongTheAxis) {
  // Free to move 1 in along +x: no position within 1 in behind an obstacle.
  const RangeSet r =
      Solve(scene_, "PISTON",
            {"(AGAINST (PISTON BODY TOP) (TABLE TOP))", "(FREE-TO-MOVE [PISTON] X 0 1)"});
  ASSERT_TRUE(r.ok()) << r.message;
  std::mt19937 rng(5);
  for (const testing::SampledPose& s : SamplePoses(r.ranges[0], r.ranges[0].all_B, rng, 100)) {
    for (double d = 0; d <= 1.0; d += 0.05) {
      EXPECT_FALSE(Collides(scene_, "PISTON", RigidTransform(Eigen::Vector3d(d, 0, 0)) * s.X_WO));
    }
  }
  // The vise pedestal (x from 1.7) blocks x in [1.7 - 1 - 0.2945, ...] near y = 0.
  EXPECT_FALSE(AnyContains(r, {0.6, 0.0, 0.275}));
  EXPECT_TRUE(AnyContains(r, {-3.0, 3.0, 0.275}));
}

TEST_F(PistonScene, FreeToRotateKeepsRoomToTurn) {
  // The pin lying on the table, along T's x, free to turn a quarter turn about the vertical through
  // its center: its 0.275 in half-length must clear everything while it turns.
  const RangeSet r =
      Solve(scene_, "PIN",
            {"(AGAINST (PISTON-PIN SIDE) (TABLE TOP))", "(FACING+ (PISTON-PIN TOP) (TABLE FRONT))",
             "(FREE-TO-ROTATE [PIN] Z 0 (DEGREE 90))"});
  ASSERT_TRUE(r.ok()) << r.message;
  std::mt19937 rng(7);
  int samples = 0;
  for (const PoseRange& range : r.ranges) {
    for (const testing::SampledPose& s : SamplePoses(range, range.all_B, rng, 40)) {
      ++samples;
      for (int k = 0; k <= 9; ++k) {
        const Eigen::Vector3d c = s.X_WO.translation();
        const RigidTransform turn(RotationZ(Degrees(10 * k)), c - RotationZ(Degrees(10 * k)) * c);
        EXPECT_FALSE(Collides(scene_, "PIN", turn * s.X_WO));
      }
    }
  }
  EXPECT_GT(samples, 0);
  // Next to the piston (0.3 in from its side) the pin can lie along x but not turn.
  const Eigen::Vector3d piston = spatial::NominalScenePoses(scene_)
                                     .X_WP[static_cast<std::size_t>(scene_.FindPart("PISTON"))]
                                     .translation();
  const Eigen::Vector3d beside(piston.x(), piston.y() + 0.2945 + 0.09, 0.0805);
  EXPECT_FALSE(AnyContains(r, beside));
  EXPECT_TRUE(AnyContains(Solve(scene_, "PIN",
                                {"(AGAINST (PISTON-PIN SIDE) (TABLE TOP))",
                                 "(FACING+ (PISTON-PIN TOP) (TABLE FRONT))"}),
                          beside));
}

TEST_F(PistonScene, ContactBetweenObjectsIsAnyFaceAgainstAnyFace) {
  // The piston touching the table: on its crown, on its open end or lying on its side (the table's
  // other faces would put it outside the workspace).
  const RangeSet r = Solve(scene_, "PISTON", {"(CONTACT [PISTON] TABLE)"});
  ASSERT_TRUE(r.ok()) << r.message;
  std::set<double> heights;
  for (const PoseRange& range : r.ranges)
    heights.insert(std::round(range.all_B.Bounds().lo.z() * 1e6) / 1e6);
  EXPECT_EQ(heights, (std::set<double>{0.275, 0.2945}));
  EXPECT_EQ(r.ranges.size(), 3u);
}

TEST_F(PistonScene, AlignedCylindersAreCoaxialAndAlignedCenteredFacesMeetAtTheirCenters) {
  SolveOptions off;
  off.avoid_collisions = false;
  // The pin coaxial with the piston's pin-hole: its center on the hole's axis.
  const RangeSet coaxial =
      Solve(scene_, "PIN", {"(ALIGNED+ (PISTON-PIN SIDE) (PISTON PIN-HOLE SIDE))"}, off);
  ASSERT_TRUE(coaxial.ok()) << coaxial.message;
  EXPECT_EQ(coaxial.ranges[0].all_B.Dimension(), 1);
  const Box3 line = coaxial.ranges[0].all_B.Bounds();
  EXPECT_NEAR(line.lo.x(), 0.0, 1e-9);
  EXPECT_NEAR(line.hi.y(), 0.0, 1e-9);
  // The pin's end face on the piston's crown, centered: a single point.
  const RangeSet centered =
      Solve(scene_, "PIN", {"(ALIGNED&CENTERED (PISTON-PIN TOP) (PISTON BODY TOP))"}, off);
  ASSERT_TRUE(centered.ok()) << centered.message;
  EXPECT_EQ(centered.ranges[0].all_B.Dimension(), 0);
  // OVERLAPS: the pin's end face over the piston's crown, at any height.
  const RangeSet over = Solve(scene_, "PIN",
                              {"(FACING- (PISTON-PIN TOP) (PISTON BODY TOP))",
                               "(OVERLAPS (PISTON-PIN TOP) (PISTON BODY TOP))"},
                              off);
  ASSERT_TRUE(over.ok()) << over.message;
  const Box3 b = over.ranges[0].some_B.Bounds();
  EXPECT_NEAR(b.hi.x(), 0.2945 + 0.0805, 1e-9);  // the discs' radii add up
}

// --- Fig 3.3: non-perpendicular constraint planes ---

const char* kGroove = R"(
lama: scene
materials: {steel: {density: 7.8}}
parts:
  - name: ROLLER
    material: steel
    components: [{name: ROLLER, type: cylinder, radius: 0.2, length: 1.0}]
workcell:
  fixtures:
    - {name: LEFT-WALL, size: [2, 1, 1], pose: {position: [0, 0.6, 0.5], angles: [-30 deg, 0, 0]}}
    - {name: RIGHT-WALL, size: [2, 1, 1], pose: {position: [0, -0.6, 0.5], angles: [30 deg, 0, 0]}}
)";

TEST(Figure3_3, ACylinderBetweenTwoSlantedFacesLiesOnTheirLine) {
  // Two SIDE-against-face constraints on faces 60 degrees apart: the constraint planes are not
  // perpendicular. The cylinder's axis must lie along both faces (their line), its center on the
  // line where the two planes (a radius out from each face) meet.
  const SceneModel scene = LoadSceneText(kGroove, "groove.yaml");
  SolveOptions off;
  off.avoid_collisions = false;
  const RangeSet r = Solve(
      scene, "ROLLER",
      {"(AGAINST (ROLLER SIDE) (LEFT-WALL RIGHT))", "(AGAINST (ROLLER SIDE) (RIGHT-WALL LEFT))"},
      off);
  ASSERT_TRUE(r.ok()) << r.message;
  for (const PoseRange& range : r.ranges) {
    EXPECT_EQ(range.all_B.Dimension(), 1);  // a segment of the line
    const DirectionSet axis = DirectionsOf(range.orientation, Eigen::Vector3d::UnitZ());
    ASSERT_EQ(axis.kind, DirectionSet::Kind::kFixed);
    EXPECT_NEAR(std::abs(axis.dir_W.x()), 1.0, 1e-9);  // along the groove
    std::mt19937 rng(6);
    for (const testing::SampledPose& s : SamplePoses(range, range.all_B, rng, 50)) {
      // A radius from both faces.
      for (const char* wall : {"LEFT-WALL", "RIGHT-WALL"}) {
        const Fixture* f = nullptr;
        for (const Fixture& fx : scene.fixtures) {
          if (fx.name == wall) f = &fx;
        }
        const Feature face = *GetFeature(
            Primitive::Cuboid(2, 1, 1),
            std::string(wall) == "LEFT-WALL" ? FeatureKind::kRight : FeatureKind::kLeft);
        const RigidTransform X_WF = f->X_TF * face.X_CF;
        const Eigen::Vector3d n = X_WF.rotation().col(2);
        EXPECT_NEAR(n.dot(s.X_WO.translation() - X_WF.translation()), 0.2, 1e-9);
      }
    }
  }
}

// --- Statuses and errors ---

TEST_F(PistonScene, UnsupportedAndBadInputAreReportedWithTheirPlace) {
  // A face against a cylinder's side with nothing fixing the turn: rolling, not representable.
  const RangeSet roll = Solve(scene_, "PISTON", {"(AGAINST (PISTON BODY TOP) (PIN SIDE))"});
  EXPECT_EQ(roll.status, RangeStatus::kUnsupported);
  EXPECT_NE(roll.message.find("rolling"), std::string::npos);
  // Unknown names and bad forms are InputErrors at their column.
  try {
    Solve(scene_, "PISTON", {"(AGAINST (PISTON BODY TOPP) (TABLE TOP))"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().col, 23);
    EXPECT_NE(e.message().find("unknown feature TOPP"), std::string::npos);
  }
  EXPECT_THROW(Solve(scene_, "PISTON", {"(AGAINST [PIN] (TABLE TOP))"}),
               InputError);  // not the piston's
  EXPECT_THROW(Solve(scene_, "PISTON", {"(ALMOST (FITS-IN [PIN] [PISTON PIN-HOLE]) 0.1)"}),
               InputError);
  EXPECT_THROW(Solve(scene_, "PISTON", {"(LEFT [PISTON] [PIN])"}), InputError);
}

}  // namespace
}  // namespace lama::constraints
