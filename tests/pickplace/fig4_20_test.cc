// The thesis's example (IV.8, Figs 4.20-4.23) on scenarios/fig4_20.yaml: every result below is
// computed from the parts' geometry and the hand's dimensions.

#include <gtest/gtest.h>

#include <algorithm>

#include "engine/model/loader.h"
#include "planner/pickplace/pickplace.h"

namespace lama::pickplace {
namespace {

// The rod's pose at the start of its insertion onto the pin, from the geometry: the pin-end's hole
// on the pin's axis, its face `gap` in beyond the pin's tip (the pin lies along T's x in the vise).
RigidTransform InsertionStart(const Scenario& s, const spatial::ScenePoses& poses, double gap) {
  const SceneModel& scene = s.scene;
  const int pin = scene.FindPart("PISTON-PIN"), rod = scene.FindPart("PISTON-ROD");
  const Part& rod_part = scene.part(rod);
  const Component& pin_end = rod_part.component(rod_part.FindComponent("PIN-END-CYL"));
  const RigidTransform& X_WPin = poses.X_WP[static_cast<std::size_t>(pin)];
  const double tip_x = X_WPin.translation().x() + scene.part(pin).component(0).primitive.length / 2;
  const Eigen::Vector3d center(tip_x + gap + pin_end.primitive.length / 2, 0,
                               X_WPin.translation().z());
  return RigidTransform(Eigen::Vector3d(center - pin_end.X_PC.translation()));
}

struct Fig420 {
  Scenario scenario = LoadScenario(std::string(LAMA_SOURCE_DIR) + "/scenarios/fig4_20.yaml");
  spatial::ScenePoses poses = spatial::NominalScenePoses(scenario.scene);
  int rod = scenario.scene.FindPart("PISTON-ROD");
  GraspWorld w = MakeGraspWorld(scenario.scene, scenario.robot, poses, rod);
  RigidTransform X_WP = poses.X_WP[static_cast<std::size_t>(rod)];
  explicit Fig420(double bar_width = 0, double finger_length = 0) {
    Part& part = scenario.scene.parts[static_cast<std::size_t>(rod)];
    if (bar_width > 0)
      part.components[static_cast<std::size_t>(part.FindComponent("BAR"))].primitive.size.x() =
          bar_width;
    if (finger_length > 0) scenario.robot.hand.finger_size.z() = finger_length;
    w = MakeGraspWorld(scenario.scene, scenario.robot, poses, rod);
  }
  double PinEndLength() const {
    const Part& part = scenario.scene.part(rod);
    return part.component(part.FindComponent("PIN-END-CYL")).primitive.length;
  }
  // From the bottom of the pin-end to the top of the shaft-end.
  double RodHeight() const {
    const auto [lo, hi] = scenario.scene.part(rod).BoundingBox();
    return hi.z() - lo.z();
  }
};

const PrunedGset& Find(const std::vector<PrunedGset>& gs, const std::string& component,
                       GsetKind kind, const std::string& side_part = "") {
  for (const PrunedGset& g : gs) {
    if (g.gset.component_name == component && g.gset.kind == kind &&
        g.gset.side.find(side_part) != std::string::npos && (side_part.size() || g.accessible))
      return g;
  }
  throw std::runtime_error("no gset " + component + " " + std::string(ToString(kind)));
}

bool BlockedBy(const PrunedGset& g, const std::string& solid_part) {
  return std::any_of(g.blocked_by.begin(), g.blocked_by.end(), [&](const Blocker& b) {
    return b.solid.find(solid_part) != std::string::npos;
  });
}

TEST(Fig420, PinEnd) {
  Fig420 f;
  const std::vector<PrunedGset> gs = GraspSets(f.w, f.X_WP);
  // PGSET[1]: the pin-end's axis lies along T's x, not upright.
  for (const PrunedGset& g : gs) {
    if (g.gset.component_name == "PIN-END-CYL" && g.gset.kind == GsetKind::kPgset1) {
      EXPECT_FALSE(g.accessible) << g.gset.side;
    }
  }
  // LGSET[3]: the fingers meet the shaft-end above (and the wrist the bar).
  const PrunedGset& l3 = Find(gs, "PIN-END-CYL", GsetKind::kLgset3, "side");
  EXPECT_TRUE(l3.accessible);
  EXPECT_EQ(l3.status(), GsetStatus::kBlocked);
  EXPECT_TRUE(BlockedBy(l3, "SHAFT-END-CYL"));
  // LGSET[2]: the Little Robot can use it (accessible in IV.5's sense), but with the rod as II.3
  // defines it, it is blocked: the bar (0.2 in along the pin-end's axis) overhangs the pin-end's
  // flat ends (0.16 in apart) by 0.02 in on each side, so any finger on them meets the bar; and
  // the rod rises higher above the disc than the fingers are long, so the wrist meets the
  // shaft-end. IV.8 says this gset is completely accessible: see docs/pickplace.md.
  const PrunedGset& l2 = Find(gs, "PIN-END-CYL", GsetKind::kLgset2, "ends");
  EXPECT_TRUE(l2.accessible);
  EXPECT_EQ(l2.status(), GsetStatus::kBlocked);
  EXPECT_TRUE(BlockedBy(l2, "BAR"));
  EXPECT_TRUE(BlockedBy(l2, "SHAFT-END-CYL"));
  const double bar_width = f.scenario.scene.part(f.rod).component(0).primitive.size.x();
  EXPECT_GT(bar_width, f.PinEndLength());
  EXPECT_LT(f.scenario.robot.hand.finger_size.z(), f.RodHeight());
}

TEST(Fig420, PinEndLgset2AccessibleOnceBarFitsAndFingersReach) {
  // The two causes, removed one at a time and together: only both give IV.8's result.
  const double pin_end = Fig420().PinEndLength(), height = Fig420().RodHeight();
  struct Case {
    double bar, finger;
    bool clear;
  };
  for (const Case& c : {Case{pin_end, 0, false}, Case{0, height + 0.01, false},
                        Case{pin_end, height + 0.01, true}}) {
    Fig420 f(c.bar, c.finger);
    const std::vector<PrunedGset> here = GraspSets(f.w, f.X_WP);
    const PrunedGset& l2 = Find(here, "PIN-END-CYL", GsetKind::kLgset2, "ends");
    EXPECT_EQ(l2.status() == GsetStatus::kClear, c.clear) << c.bar << " " << c.finger;
    if (c.clear) {
      // ... and at the insertion start the fingers meet the piston (IV.8: "a contact between the
      // fingers and the sides of the piston"): the pin-end cannot provide the grasp.
      const std::vector<PrunedGset> at_insertion =
          GraspSets(f.w, InsertionStart(f.scenario, f.poses, 0.01));
      const PrunedGset& there = Find(at_insertion, "PIN-END-CYL", GsetKind::kLgset2, "ends");
      EXPECT_NE(there.status(), GsetStatus::kClear);
      EXPECT_TRUE(std::any_of(there.blocked_by.begin(), there.blocked_by.end(),
                              [](const Blocker& b) { return b.object == "PISTON"; }));
    }
  }
}

TEST(Fig420, BarBlockedByShaftEnd) {
  Fig420 f;
  const std::vector<PrunedGset> gs = GraspSets(f.w, f.X_WP);
  std::vector<const PrunedGset*> bar;
  for (const PrunedGset& g : gs)
    if (g.gset.component_name == "BAR" && g.gset.kind == GsetKind::kLgset && g.accessible)
      bar.push_back(&g);
  ASSERT_EQ(bar.size(), 2u);  // "Only two LGSETs are accessible"
  for (const PrunedGset* g : bar) EXPECT_TRUE(BlockedBy(*g, "SHAFT-END-CYL")) << g->gset.side;
  // Fingers on LEFT/RIGHT (closing across the shaft-end's axis) meet the shaft-end, whose radius
  // exceeds the bar's half width: blocked everywhere.
  const PrunedGset& lr = Find(gs, "BAR", GsetKind::kLgset, "LEFT/RIGHT from TOP");
  EXPECT_EQ(lr.status(), GsetStatus::kBlocked);
  // On FRONT/BACK the fingers pass beside the shaft-end; only the wrist meets it, for tips lower
  // than the shaft-end's top minus the finger length.
  const PrunedGset& fb = Find(gs, "BAR", GsetKind::kLgset, "FRONT/BACK from TOP");
  EXPECT_EQ(fb.status(), GsetStatus::kPartlyBlocked);
  const Part& rod = f.scenario.scene.part(f.rod);
  const double shaft_top = rod.component(0).primitive.size.z() / 2 +
                           2 * rod.component(rod.FindComponent("SHAFT-END-CYL")).primitive.radius;
  EXPECT_NEAR(fb.legal.Bounds().lo.y(), shaft_top - f.scenario.robot.hand.finger_size.z(), 1e-6);
  // IV.4.1's rule applied literally to the wrist (every tip below an obstacle's top) blocks it all,
  // as Fig 4.22 shows.
  PruneOptions literal;
  literal.thesis_wrist_rule = true;
  const std::vector<PrunedGset> literal_gs = GraspSets(f.w, f.X_WP, {0, 0, 0}, literal);
  const PrunedGset& fb_literal = Find(literal_gs, "BAR", GsetKind::kLgset, "FRONT/BACK from TOP");
  EXPECT_EQ(fb_literal.status(), GsetStatus::kBlocked);
}

TEST(Fig420, ShaftEndLgset2PreferredToLgset3) {
  Fig420 f;
  const std::vector<PrunedGset> gs = GraspSets(f.w, f.X_WP);
  for (const PrunedGset& g : gs) {
    if (g.gset.component_name == "SHAFT-END-CYL" && g.gset.kind == GsetKind::kPgset1) {
      EXPECT_FALSE(g.accessible);
    }
  }
  const PrunedGset& l2 = Find(gs, "SHAFT-END-CYL", GsetKind::kLgset2, "ends");
  const PrunedGset& l3 = Find(gs, "SHAFT-END-CYL", GsetKind::kLgset3, "side");
  EXPECT_EQ(l2.status(), GsetStatus::kClear);
  EXPECT_EQ(l3.status(), GsetStatus::kClear);
  const std::optional<GraspChoice> c = ChooseGrasp({l3, l2}, f.w, f.X_WP);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->gset.gset.kind, GsetKind::kLgset2);
  EXPECT_EQ(c->index, 1);
}

TEST(Fig420, ChoiceOverTheOperation) {
  // IV.1.3 / IV.2: the ranges at the start, at the insertion start and over the insertion's
  // motion along the pin (onto 0.1 in of it), intersected; then IV.6's choice.
  Fig420 f;
  const RigidTransform X_ins = InsertionStart(f.scenario, f.poses, 0.01);
  const std::vector<PartMotion> op{{f.X_WP, {0, 0, 0}}, {X_ins, {0, 0, 0}}, {X_ins, {-0.12, 0, 0}}};
  PruneOptions literal;
  literal.thesis_wrist_rule = true;
  // With the thesis's wrist rule the bar is ruled out and the shaft-end's LGSET[2] is chosen, as
  // in IV.8.
  const std::optional<GraspChoice> thesis =
      ChooseGrasp(GraspRangesOver(f.w, op, literal), f.w, f.X_WP);
  ASSERT_TRUE(thesis);
  EXPECT_EQ(thesis->gset.gset.component_name, "SHAFT-END-CYL");
  EXPECT_EQ(thesis->gset.gset.kind, GsetKind::kLgset2);
  // With the exact wrist rule the bar's FRONT/BACK LGSET keeps a legal range over the whole
  // operation, and an LGSET on a cuboid ranks first.
  const std::vector<PrunedGset> exact = GraspRangesOver(f.w, op);
  const std::optional<GraspChoice> c = ChooseGrasp(exact, f.w, f.X_WP);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->gset.gset.component_name, "BAR");
  EXPECT_EQ(c->gset.gset.kind, GsetKind::kLgset);
  EXPECT_GT(c->area, 0.0);
  // The chosen grasp holds at every situation: the hand there meets nothing.
}

}  // namespace
}  // namespace lama::pickplace
