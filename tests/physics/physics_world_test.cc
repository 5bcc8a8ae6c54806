// The Bullet world: resting contact and its force, the exact pin-in-hole contact against Bullet's
// GJK, friction-limited grips, contact names, determinism.

#include "engine/physics/physics_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "engine/common/units.h"
#include "engine/model/loader.h"

namespace lama::physics {
namespace {

const char* kScene = R"(
lama: scene
units: in
materials:
  steel: {density: 7.85}
friction: {default: 0.3}
parts:
  - name: BLOCK
    material: steel
    components:
      - {name: BOX, type: cuboid, size: [0.5, 0.4, 0.3]}
  - name: RING
    material: steel
    components:
      - {name: BODY, type: cylinder, radius: 0.134, length: 0.16}
      - {name: HOLE, type: cylinder-hole, radius: 0.081, length: 0.16, link: {to: BODY}}
  - name: PIN
    material: steel
    components:
      - {name: PIN, type: cylinder, radius: 0.0805, length: 0.55}
workcell:
  table: {size: [12, 12, 1], material: steel}
)";

const SceneModel& Scene() {
  static const SceneModel s = LoadSceneText(kScene, "inline.yaml");
  return s;
}

BodyId AddTable(PhysicsWorld* w) {
  BoxBodySpec t;
  t.name = "TABLE";
  t.boxes.push_back({"TABLE", Scene().table.size, Scene().table.X_T_box(), "steel"});
  return w->AddBoxes(t);
}

void StepFor(PhysicsWorld* w, double seconds) {
  const long n = std::lround(seconds / w->settings().time_step_s);
  for (long i = 0; i < n; ++i) w->Step();
}

TEST(PhysicsWorldTest, BlockRestsOnTheTableWithItsWeight) {
  PhysicsWorld w(Scene(), WorldSettings{});
  const BodyId table = AddTable(&w);
  const BodyId block =
      w.AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(0, 0, 0.151)));
  StepFor(&w, 0.3);
  EXPECT_NEAR(w.Pose(block).translation().z(), 0.15, 1e-4);
  double normal = 0;
  bool named = false;
  for (const Contact& c : w.contacts()) {
    const bool pair =
        (c.a.body == block && c.b.body == table) || (c.a.body == table && c.b.body == block);
    if (!pair) continue;
    normal += c.normal_impulse_ns / w.settings().time_step_s;
    const SurfaceId& mine = c.a.body == block ? c.a : c.b;
    const SurfaceId& other = c.a.body == block ? c.b : c.a;
    named =
        named || (w.SurfaceName(mine) == "BLOCK/BOX/BOTTOM" && w.SurfaceName(other) == "TABLE/TOP");
  }
  EXPECT_TRUE(named);
  const double weight = w.mass_kg(block) * 9.80665;
  EXPECT_NEAR(normal, weight, 0.03 * weight);
}

// The ring hangs on a kinematic pin through its hole: it drops by the clearance, touching the
// hole's face at the top. Returns the drop, the world's counters and the names of the last
// contact carrying the ring.
struct RingHang {
  double drop = 0.0;
  PhysicsWorld::Stats stats;
  std::string names;
};
RingHang HangRing(const WorldSettings& ws) {
  PhysicsWorld w(Scene(), ws);
  AddTable(&w);
  const RigidTransform along_x = RigidTransform::FromAnglesOffset({0, kPi / 2, 0}, {0, 0, 1.0});
  const BodyId pin = w.AddPart(Scene().FindPart("PIN"), along_x);
  w.SetKind(pin, BodyKind::kKinematic);
  const BodyId ring = w.AddPart(Scene().FindPart("RING"), along_x);
  StepFor(&w, 0.2);
  RingHang out;
  out.stats = w.stats();
  for (const Contact& c : w.contacts()) {
    if (c.normal_impulse_ns > 0 && (c.a.body == ring || c.b.body == ring))
      out.names = w.SurfaceName(c.a) + " " + w.SurfaceName(c.b);
  }
  out.drop = w.Pose(ring).translation().z() - 1.0;
  return out;
}

// The exact contact and Bullet's GJK agree.
TEST(PhysicsWorldTest, RingHangsOnAPinByTheClearance) {
  const RingHang exact = HangRing(WorldSettings{});
  EXPECT_NEAR(exact.drop, -0.0005, 2e-5);
  EXPECT_GT(exact.stats.exact_pairs, 0);
  // GJK only while the falling ring's first impact penetrates
  EXPECT_LT(exact.stats.gjk_pairs, exact.stats.exact_pairs / 10);
  EXPECT_TRUE(exact.names == "RING/HOLE/SIDE PIN/PIN/SIDE" ||
              exact.names == "PIN/PIN/SIDE RING/HOLE/SIDE")
      << exact.names;
  WorldSettings gjk_only;
  gjk_only.exact_pin_in_hole = false;
  const RingHang gjk = HangRing(gjk_only);
  EXPECT_EQ(gjk.stats.exact_pairs, 0);
  EXPECT_NEAR(gjk.drop, exact.drop, 2e-5);  // Bullet's GJK on the same pieces agrees
}

// Two parts keep the list of their pieces' pairs (compound_pair_collision.h) while they move less
// than its skin relative to each other: the ring settling on the pin by the clearance makes it
// once or twice in 400 steps, not every step, and hangs as it does with Bullet's walk of both
// trees every step (skin 0).
TEST(PhysicsWorldTest, TwoPartsKeepTheirPiecePairsWhileTheyHardlyMove) {
  const RingHang listed = HangRing(WorldSettings{});
  EXPECT_GE(listed.stats.pair_lists, 1);
  EXPECT_LE(listed.stats.pair_lists, 3);
  EXPECT_NEAR(listed.drop, -0.0005, 2e-5);
  WorldSettings walked;
  walked.pair_list_skin_in = 0.0;
  const RingHang bullet = HangRing(walked);
  EXPECT_EQ(bullet.stats.pair_lists, 0);
  EXPECT_NEAR(bullet.drop, listed.drop, 1e-6);
  EXPECT_EQ(bullet.names, listed.names);
}

// The piston let go on the clamped pin after its partial insertion (Fig 1.8 step 6) hangs on one
// boss, its centre of mass beyond the pin's tip: tilted by the clearance, it is pressed at two
// points, the boss's outer mouth and its inner edge, and friction holds it there. Returns how far
// it moves along the pin (x) and down (z) over 2 s once it has settled.
std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `turned_about`: the axis the piston is turned half a turn about to put its crown down (x or y;
// the plan's turn is about y).
Eigen::Vector2d PistonWalkOnThePin(const SceneModel& s, const WorldSettings& settings,
                                   const Eigen::Vector3d& turned_about = Eigen::Vector3d::UnitX()) {
  PhysicsWorld w(s, settings);
  const int pin = s.FindPart("PISTON-PIN");
  const Part& p = s.part(s.FindPart("PISTON"));
  const Component& hole = p.component(p.FindComponent("PIN-HOLE"));
  // The pin along T's x, its tip at x = 0.275, kinematic as the vise holds it.
  const Eigen::Matrix3d along_x = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).matrix();
  w.SetKind(w.AddPart(pin, RigidTransform(along_x, Eigen::Vector3d(0, 0, 1))),
            BodyKind::kKinematic);
  // The piston crown down, as the plan holds it, its pin-hole 0.25 in onto the pin and resting on
  // the pin's top.
  const double clearance = hole.primitive.radius - s.part(pin).component(0).primitive.radius;
  const Eigen::Matrix3d crown_down = Eigen::AngleAxisd(kPi, turned_about).matrix();
  const Eigen::Vector3d hole_T(0.275 - 0.25 + hole.primitive.length / 2, 0, 1 - clearance);
  const BodyId body =
      w.AddPart(s.FindPart("PISTON"),
                RigidTransform(crown_down, hole_T - crown_down * hole.X_PC.translation()));
  StepFor(&w, 0.5);  // it tilts onto its two contacts
  const Eigen::Vector3d settled = w.Pose(body).translation();
  StepFor(&w, 2.0);
  const Eigen::Vector3d d = w.Pose(body).translation() - settled;
  return Eigen::Vector2d(d.x(), d.z());
}

TEST(PhysicsWorldTest, APistonHangingOnAPinStaysPut) {
  // The shipped piston with bosses 0.1245 in thick instead of 0.06 (its cavity as it was before
  // the rod's small end had to fit beside the pin's tip): tilted 0.008 rad on the pin.
  const std::string dir = std::string(LAMA_SOURCE_DIR) + "/scenes";
  std::string text = ReadTextFile(dir + "/enya15_parts.yaml");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"size: [0.469, 0.26, 0.45]", "size: [0.34, 0.14, 0.45]"},
           {"radius: 0.2345", "radius: 0.17"},
           {"offset: [0, 0.045, -0.05]", "offset: [0, 0.07, -0.05]"},
           {"radius: 0.2345", "radius: 0.17"},
           {"offset: [0, -0.045, -0.05]", "offset: [0, -0.07, -0.05]"},
           {"at: [-0.2345]", "at: [-0.17]"}}) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  const SceneModel thick = LoadSceneText(text, "thick_bosses.yaml", dir);
  const Eigen::Vector2d walk = PistonWalkOnThePin(thick, WorldSettings{});
  EXPECT_LT(std::abs(walk.x()), 2e-4);
  EXPECT_LT(std::abs(walk.y()), 1e-4);
  // Bullet's split-impulse default (a tenth of the rotation applied) and 30 iterations: it walks
  // (world_settings.h).
  // Rest-sleep is off (rest_distance_in 0) to see the solver alone.
  WorldSettings bullet_defaults;
  bullet_defaults.split_impulse_turn_erp = 0.1;
  bullet_defaults.solver_iterations = 30;
  bullet_defaults.rest_distance_in = 0.0;
  EXPECT_GT(std::abs(PistonWalkOnThePin(thick, bullet_defaults).x()), 0.005);
  // The shipped bosses, 0.06 in thick, tilt it 0.016 rad: the solver alone rocks it and it creeps,
  // about 0.004 in/s; it rests within rest_distance_in, so it sleeps where it settled and stays.
  const SceneModel shipped = LoadScene(dir + "/enya15_parts.yaml");
  WorldSettings no_rest;
  no_rest.rest_distance_in = 0.0;
  EXPECT_GT(std::abs(PistonWalkOnThePin(shipped, no_rest).x()), 0.004);
  EXPECT_LT(std::abs(PistonWalkOnThePin(shipped, WorldSettings{}).x()), 1e-6);
  // Turned about y, as the plan holds it, its rocking about y flips the sign of its quaternion
  // (q and -q are one rotation): the rest rule measures the shortest turn, so it rests as well.
  EXPECT_LT(std::abs(PistonWalkOnThePin(shipped, WorldSettings{}, Eigen::Vector3d::UnitY()).x()),
            1e-6);
}

// Parts that touch rest together: Bullet wakes a sleeping body whose island (the bodies whose
// bounding boxes overlap) has an awake one, so the rest rule puts a whole island to sleep once
// every part in it has rested. A block on the table and one dropped onto it settle at different
// times; Bullet's own speed thresholds are off, so only the rest rule can put them to sleep.
// (Put to sleep one by one, each was woken by the other, its rest window began again, and they
// never slept.)
TEST(PhysicsWorldTest, PartsThatTouchRestTogether) {
  const auto run = [](double rest_distance_in, bool* lower_asleep, bool* upper_asleep) {
    WorldSettings ws;
    ws.sleep_speed_in_s = 0.0;
    ws.sleep_turn_rad_s = 0.0;
    ws.rest_distance_in = rest_distance_in;
    PhysicsWorld w(Scene(), ws);
    AddTable(&w);
    const BodyId lower =
        w.AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(0, 0, 0.15)));
    const BodyId upper =
        w.AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(0.1, 0, 0.47)));
    StepFor(&w, 1.0);
    *lower_asleep = w.asleep(lower);
    *upper_asleep = w.asleep(upper);
    return w.Pose(upper).translation().z();
  };
  bool lower = false;
  bool upper = false;
  EXPECT_NEAR(run(WorldSettings{}.rest_distance_in, &lower, &upper), 0.45, 1e-4);
  EXPECT_TRUE(lower);
  EXPECT_TRUE(upper);
  run(0.0, &lower, &upper);
  EXPECT_FALSE(lower);
  EXPECT_FALSE(upper);
}

// A part asleep beside the hand (a driven body that never sleeps) stays asleep while nothing of
// the hand is within reach of it, their bounding boxes overlapping: Bullet's islands joined the
// two and woke the part (the rod in its stand was solved at 40 us a step while the fingers came
// down around it). Once they have a contact point it wakes.
// A block on the table, stepped until it has settled (1 s): the caller checks it sleeps.
BodyId SettledBlockOnTheTable(PhysicsWorld* w) {
  AddTable(w);
  const BodyId block =
      w->AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(0, 0, 0.15)));
  StepFor(w, 1.0);
  return block;
}

TEST(PhysicsWorldTest, APartBesideTheHandSleepsUntilTheHandComesWithinReach) {
  const auto run = [](double gap_in) {
    PhysicsWorld w(Scene(), WorldSettings{});
    const BodyId block = SettledBlockOnTheTable(&w);
    EXPECT_TRUE(w.asleep(block));
    BoxBodySpec hand;  // a finger beside the block's +x face (the block is 0.5 in long)
    hand.name = "HAND";
    hand.kind = BodyKind::kDynamic;
    hand.X_TR = RigidTransform(Eigen::Vector3d(0.25 + 0.05 + gap_in, 0, 0.2));
    hand.boxes.push_back({"FINGER", Eigen::Vector3d(0.1, 0.3, 0.3), RigidTransform(), "steel"});
    hand.mass_kg = 1.0;
    hand.inertia_kg_in2 = Eigen::Vector3d::Constant(1.0);
    const BodyId h = w.AddBoxes(hand);
    w.SetGravityEnabled(h, false);
    bool woke = false;
    for (int i = 0; i < 1000; ++i) {
      w.Step();
      woke = woke || !w.asleep(block);
    }
    return !woke;
  };
  EXPECT_TRUE(run(0.002));   // the bounding boxes overlap (grown by 0.003 in and more)
  EXPECT_FALSE(run(-1e-5));  // touching (box against box has no points short of touching)
}

// A part asleep on the table costs the narrow phase nothing: static bodies sleep too, and Bullet
// tests a pair only while one of the two is awake. (Kept awake, the table was tested against each
// part sleeping on it every step: the rod of the piston assembly cost 7.5 us a step.)
TEST(PhysicsWorldTest, APartAsleepOnTheTableIsNotTestedAgainstIt) {
  PhysicsWorld w(Scene(), WorldSettings{});
  const BodyId block = SettledBlockOnTheTable(&w);
  ASSERT_TRUE(w.asleep(block));
  const long pairs = w.stats().piece_pairs;
  EXPECT_GT(pairs, 0);  // it was tested while it settled
  StepFor(&w, 0.5);
  EXPECT_EQ(w.stats().piece_pairs, pairs);
  EXPECT_GT(w.stats().manifolds, 0);  // its contact with the table is kept
}

// Contact points are named again whenever what names them changes (PhysicsWorld keeps the names
// of points whose bodies, pieces, places and normals are as they were the step before): a block
// asleep on the table, turned over where it lies, touches the table with its top.
TEST(PhysicsWorldTest, APartTurnedOverInPlaceNamesItsOtherFace) {
  PhysicsWorld w(Scene(), WorldSettings{});
  const BodyId block = SettledBlockOnTheTable(&w);
  ASSERT_TRUE(w.asleep(block));
  const auto faces_on_table = [&] {
    std::set<std::string> names;
    for (const Contact& c : w.contacts()) {
      if (c.a.body == block) names.insert(w.SurfaceName(c.a));
      if (c.b.body == block) names.insert(w.SurfaceName(c.b));
    }
    return names;
  };
  StepFor(&w, 0.1);  // asleep, the same points every step
  EXPECT_EQ(faces_on_table(), std::set<std::string>{"BLOCK/BOX/BOTTOM"});
  const RigidTransform X = w.Pose(block);
  w.SetPose(block,
            RigidTransform(
                X.rotation() * Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                X.translation()));
  w.Step();
  EXPECT_EQ(faces_on_table(), std::set<std::string>{"BLOCK/BOX/TOP"});
}

// A piece moved within its body (a finger, PhysicsWorld::SetBoxPose) makes its body's lists
// again: the hand has not moved since the block settled between its fingers, 0.1 in from each,
// but the finger moved onto the block now touches it.
TEST(PhysicsWorldTest, AFingerMovedInItsHandMakesItsPiecePairsAgain) {
  PhysicsWorld w(Scene(), WorldSettings{});
  AddTable(&w);
  BoxBodySpec hand;  // the block is 0.5 in long along x
  hand.name = "HAND";
  hand.kind = BodyKind::kKinematic;
  hand.X_TR = RigidTransform(Eigen::Vector3d(0, 0, 0.15));
  hand.boxes.push_back({"FINGER-", Eigen::Vector3d(0.1, 0.3, 0.3),
                        RigidTransform(Eigen::Vector3d(-0.4, 0, 0)), "steel"});
  hand.boxes.push_back({"FINGER+", Eigen::Vector3d(0.1, 0.3, 0.3),
                        RigidTransform(Eigen::Vector3d(0.4, 0, 0)), "steel"});
  const BodyId h = w.AddBoxes(hand);
  const BodyId block =
      w.AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(0, 0, 0.15)));
  const auto touching = [&] {
    for (const Contact& c : w.contacts()) {
      const bool pair =
          (c.a.body == h && c.b.body == block) || (c.a.body == block && c.b.body == h);
      if (pair && c.distance_in < 1e-5) return true;
    }
    return false;
  };
  StepFor(&w, 1.0);  // the block settles (its list with the hand is empty: beyond the skin)
  ASSERT_FALSE(touching());
  const long lists = w.stats().pair_lists;
  w.SetBoxPose(h, 1, RigidTransform(Eigen::Vector3d(0.3 - 1e-5, 0, 0)));
  w.Step();
  EXPECT_GT(w.stats().pair_lists, lists);
  EXPECT_TRUE(touching());
}

// The benchmarks' counters (bench/run_bench): every step counted and timed, none busy (a block on
// the table has a manifold or two, not PhysicsWorld::kBusyManifolds).
TEST(PhysicsWorldTest, StatsCountAndTimeEveryStep) {
  PhysicsWorld w(Scene(), WorldSettings{});
  AddTable(&w);
  w.AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(0, 0, 0.15)));
  StepFor(&w, 0.1);
  const PhysicsWorld::Stats st = w.stats();
  EXPECT_EQ(st.steps, w.step_count());
  EXPECT_GT(st.step_wall_s, 0.0);
  EXPECT_EQ(st.busy_steps, 0);
  EXPECT_EQ(st.busy_wall_s, 0.0);
}

// The pin pushed along the piston's pin-hole from the near boss across the cavity with `force_n`
// for half a second: how far its leading end gets, along the hole from its center (the far boss's
// cavity mouth is at -0.2345, its bore beyond). A free pin so pushed that enters the bore runs on
// through it.
// The piston crown down, fixed, its pin-hole along T's x, centered at (0, 0, 1).
void AddPistonWithItsPinHoleAlongX(PhysicsWorld* w, const SceneModel& s) {
  const Part& p = s.part(s.FindPart("PISTON"));
  const Component& hole = p.component(p.FindComponent("PIN-HOLE"));
  const Eigen::Matrix3d crown_down = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).matrix();
  const Eigen::Vector3d hole_T(0, 0, 1);
  w->SetKind(w->AddPart(s.FindPart("PISTON"),
                        RigidTransform(crown_down, hole_T - crown_down * hole.X_PC.translation())),
             BodyKind::kKinematic);
}

double PinTipAfterPush(const SceneModel& s, double force_n) {
  PhysicsWorld w(s, WorldSettings{});
  AddPistonWithItsPinHoleAlongX(&w, s);
  // The pin in the near boss, its tip 0.0345 in short of the far mouth: its weight, off the boss,
  // tips it down in the boss's clearance (2 x 0.0005 / 0.06 rad, 0.008 in at the far mouth).
  const Eigen::Matrix3d along_x = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).matrix();
  const BodyId pin =
      w.AddPart(s.FindPart("PISTON-PIN"), RigidTransform(along_x, Eigen::Vector3d(0.075, 0, 1)));
  w.SetSleepAllowed(pin, false);  // pushed, as the jaw pushes it
  StepFor(&w, 0.3);
  double furthest = 0.0;
  const long n = std::lround(0.5 / w.settings().time_step_s);
  for (long i = 0; i < n; ++i) {
    w.ApplyForce(pin, Eigen::Vector3d(-force_n, 0, 0));
    w.Step();
    furthest = std::min(furthest, w.Pose(pin).translation().x() - 0.275);
  }
  return furthest;
}

TEST(PhysicsWorldTest, TheFarBossChamferLeadsTheDroopingPinIn) {
  // Shipped: the far boss's cavity mouth is chamfered 0.015 in x 45 deg, and the pin's drooping
  // tip, pushed with 0.02 N, rides up it into the bore.
  const std::string dir = std::string(LAMA_SOURCE_DIR) + "/scenes";
  const SceneModel shipped = LoadScene(dir + "/enya15_parts.yaml");
  EXPECT_LT(PinTipAfterPush(shipped, 0.02), -0.2345 - 0.015 - 0.01);
  // Sharp, it stops on the boss's face below the bore.
  SceneModel sharp = shipped;
  Part& piston = sharp.parts[static_cast<std::size_t>(sharp.FindPart("PISTON"))];
  piston.components[static_cast<std::size_t>(piston.FindComponent("PIN-HOLE"))]
      .primitive.mouth_chamfer = 0.0;
  EXPECT_GT(PinTipAfterPush(sharp, 0.02), -0.2345 - 0.001);
}

// The pin lying in both bosses, through the far boss's chamfered cavity mouth: where its side
// passes the chamfer's edge with the bore, only that edge can touch it, and the piece's bore face
// holds it there exactly, as a sharp mouth's does: GJK is left nothing to do.
struct PinInBosses {
  double drop = 0.0;
  long gjk_pairs = 0;  // over the last 0.1 s
};
PinInBosses LayPinInBosses(const SceneModel& s) {
  PhysicsWorld w(s, WorldSettings{});
  AddPistonWithItsPinHoleAlongX(&w, s);
  // Centred: its ends 0.275 in from the centre, 0.0255 in past the far chamfer's edge (0.2495).
  const Eigen::Matrix3d along_x = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).matrix();
  const BodyId pin =
      w.AddPart(s.FindPart("PISTON-PIN"), RigidTransform(along_x, Eigen::Vector3d(0, 0, 1)));
  w.SetSleepAllowed(pin, false);
  StepFor(&w, 0.2);
  const long gjk_before = w.stats().gjk_pairs;
  StepFor(&w, 0.1);
  PinInBosses out;
  out.gjk_pairs = w.stats().gjk_pairs - gjk_before;
  out.drop = w.Pose(pin).translation().z() - 1.0;
  return out;
}

TEST(PhysicsWorldTest, APinPassingAChamferedMouthRestsOnTheBoreExactly) {
  const std::string dir = std::string(LAMA_SOURCE_DIR) + "/scenes";
  const SceneModel shipped = LoadScene(dir + "/enya15_parts.yaml");
  SceneModel sharp = shipped;
  Part& piston = sharp.parts[static_cast<std::size_t>(sharp.FindPart("PISTON"))];
  piston.components[static_cast<std::size_t>(piston.FindComponent("PIN-HOLE"))]
      .primitive.mouth_chamfer = 0.0;
  const PinInBosses chamfered = LayPinInBosses(shipped);
  const PinInBosses square = LayPinInBosses(sharp);
  EXPECT_EQ(chamfered.gjk_pairs, 0);
  EXPECT_EQ(square.gjk_pairs, 0);
  // It lies on the bores' bottoms: down by the radial clearance, either way.
  EXPECT_NEAR(chamfered.drop, -0.0005, 2e-5);
  EXPECT_NEAR(chamfered.drop, square.drop, 2e-6);
}

// The pin settling in the near boss of the piston and pushed on into the far one, its pose at every
// step.
struct PushedPin {
  std::vector<double> poses;
  PhysicsWorld::Stats stats;
};
PushedPin PushAndTwistPin(const WorldSettings& ws) {
  const SceneModel s = LoadScene(std::string(LAMA_SOURCE_DIR) + "/scenes/enya15_parts.yaml");
  PhysicsWorld w(s, ws);
  AddPistonWithItsPinHoleAlongX(&w, s);
  const Eigen::Matrix3d along_x = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).matrix();
  const BodyId pin =
      w.AddPart(s.FindPart("PISTON-PIN"), RigidTransform(along_x, Eigen::Vector3d(0.075, 0, 1)));
  w.SetSleepAllowed(pin, false);
  PushedPin out;
  const long n = std::lround(0.6 / w.settings().time_step_s);
  for (long i = 0; i < n; ++i) {
    // Settling in the near boss for 0.2 s, tipping down in its clearance; then pushed in and back
    // out, 0.05 s each way.
    const double t = static_cast<double>(i) * w.settings().time_step_s;
    if (t > 0.2)
      w.ApplyForce(pin, Eigen::Vector3d(std::fmod(t, 0.1) < 0.05 ? -0.014 : 0.014, 0, 0));
    w.Step();
    const RigidTransform X = w.Pose(pin);
    for (int k = 0; k < 3; ++k) out.poses.push_back(X.translation()[k]);
    for (int k = 0; k < 9; ++k) out.poses.push_back(X.rotation()(k / 3, k % 3));
  }
  out.stats = w.stats();
  return out;
}

// The culling's answers for two parts' pieces are remembered while what has changed since cannot
// change them (compound_pair_collision.h): the pin runs the same course, bit for bit, as with
// every answer worked out at every step, and most answers come from memory.
TEST(PhysicsWorldTest, RememberedCullingAnswersAsWorkingItOutDoes) {
  WorldSettings every_step;
  every_step.remember_culling = false;
  const PushedPin worked = PushAndTwistPin(every_step);
  const PushedPin remembered = PushAndTwistPin(WorldSettings{});
  EXPECT_EQ(worked.stats.culling_remembered, 0);
  // Of the pairs the culling was asked about, working it out every step.
  EXPECT_GT(remembered.stats.culling_remembered, worked.stats.piece_pairs / 2);
  ASSERT_EQ(worked.poses.size(), remembered.poses.size());
  EXPECT_TRUE(worked.poses == remembered.poses);
  // It slid in the bosses, in and out.
  double lo = 1.0;
  double hi = -1.0;
  for (std::size_t k = 0; k < remembered.poses.size(); k += 12) {
    lo = std::min(lo, remembered.poses[k]);
    hi = std::max(hi, remembered.poses[k]);
  }
  EXPECT_GT(hi - lo, 0.05);
}

TEST(PhysicsWorldTest, HolesGetEnoughPieces) {
  PhysicsWorld w(Scene(), WorldSettings{});
  // The tightest fit in the scene is the pin in the ring: 0.0005 in; corners within a tenth.
  const BodyId ring = w.AddPart(Scene().FindPart("RING"), RigidTransform());
  const int n = w.piece_count(ring);
  EXPECT_LE(0.081 * (1 / std::cos(kPi / n) - 1), 0.1 * 0.0005);
  EXPECT_EQ(w.piece_count(w.AddPart(Scene().FindPart("PIN"), RigidTransform())), 1);
}

// A kinematic holder at (0, 0, 1): one finger beside where a block centred there would be.
BodyId AddHolder(PhysicsWorld* w) {
  BoxBodySpec holder;
  holder.name = "HAND";
  holder.kind = BodyKind::kKinematic;
  holder.X_TR = RigidTransform(Eigen::Vector3d(0, 0, 1.0));
  holder.boxes.push_back({"FINGER", Eigen::Vector3d(0.1, 0.3, 0.3),
                          RigidTransform(Eigen::Vector3d(0.3, 0, 0)), "steel"});
  return w->AddBoxes(holder);
}

// A block held by a kinematic holder: friction holds its weight when the limit is above it and
// lets it slide when below.
double GripSlip(double limit_n, GripState* state) {
  PhysicsWorld w(Scene(), WorldSettings{});
  const BodyId h = AddHolder(&w);
  const BodyId block =
      w.AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(0, 0, 1.0)));
  w.SetCollisionEnabled(h, block, false);
  const JointId grip =
      w.AddGrip(h, block, RigidTransform(Eigen::Vector3d(0, 0, 1.0)), {limit_n, 1.0});
  StepFor(&w, 0.1);
  *state = w.Grip(grip);
  return w.Pose(block).translation().z() - 1.0;
}

TEST(PhysicsWorldTest, GripsSlipBeyondTheirFrictionLimit) {
  const double weight = 0.5 * 0.4 * 0.3 * 16.387064 * 7.85e-3 * 9.80665;  // N
  GripState held;
  EXPECT_NEAR(GripSlip(4 * weight, &held), 0.0, 1e-5);
  EXPECT_FALSE(held.slipping);
  EXPECT_NEAR(held.force_on_held_T.z(), weight, 0.02 * weight);
  GripState slips;
  const double drop = GripSlip(0.5 * weight, &slips);
  // Half its weight held: it falls with g/2 for 0.1 s, about 0.97 in.
  EXPECT_LT(drop, -0.5);
  EXPECT_TRUE(slips.slipping);
  EXPECT_GT(slips.slip_in, 0.5);
  EXPECT_NEAR(slips.force_on_held_T.z(), 0.5 * weight, 0.02 * weight);
}

// A block held in a kinematic holder at (0, 0, 1) with another block resting on it, off the
// finger; after 0.4 s, when the upper one has rested there long enough to ride.
struct HeldStack {
  BodyId holder;
  BodyId lower;
  BodyId upper;
  JointId grip;
};
HeldStack HoldAStack(PhysicsWorld* w, double grip_limit_n) {
  HeldStack s;
  s.holder = AddHolder(w);
  s.lower = w->AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(0, 0, 1.0)));
  s.upper = w->AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(-0.05, 0, 1.3)));
  w->SetCollisionEnabled(s.holder, s.lower, false);
  w->SetSleepAllowed(s.lower, false);  // as the hand's island keeps it awake
  s.grip = w->AddGrip(s.holder, s.lower, RigidTransform(Eigen::Vector3d(0, 0, 1.0)),
                      {grip_limit_n, 1.0});
  StepFor(w, 0.4);
  return s;
}

// A part resting on a held part rides with it (WorldSettings::ride_with_carrier): joined rigidly
// once it has stayed put on it for sleep_after_s, its weight still on the grip, its pieces no
// longer touching the carrier's; anything of the two touching something else ends the ride, and
// their contacts are back at the next step.
TEST(PhysicsWorldTest, APartRestingOnAHeldPartRidesWithIt) {
  const double weight = 0.5 * 0.4 * 0.3 * 16.387064 * 7.85e-3 * 9.80665;  // N, one block
  // Rounded to a hundredth, for the logs.
  const auto Near = [](const std::string& what, double v) {
    return what + ": " + std::to_string(std::lround(v * 100) / 100.0).substr(0, 4);
  };
  const auto run = [&](bool ride, std::vector<std::string>* log) {
    WorldSettings ws;
    ws.ride_with_carrier = ride;
    PhysicsWorld w(Scene(), ws);
    AddTable(&w);
    const HeldStack held = HoldAStack(&w, 10 * weight);
    const BodyId h = held.holder;
    const BodyId lower = held.lower;
    const BodyId upper = held.upper;
    const JointId grip = held.grip;
    log->push_back("riding after rest: " + std::to_string(w.riding(upper)));
    log->push_back("stats riding: " + std::to_string(w.stats().riding));
    // Carried 0.5 in along x at 1 in/s, then lowered until the lower block lands on the table.
    const double dt = w.settings().time_step_s;
    const RigidTransform upper_in_lower_before = w.Pose(lower).inverse() * w.Pose(upper);
    log->push_back(Near("grip force at rest / weights", w.Grip(grip).force_on_held_T.z() / weight));
    // Smoothly, as the axes move: 0.5 in along x in 1 s (at most 2.5 in/s^2).
    const long steps = std::lround(1.0 / dt);
    double x = 0.0;
    for (long i = 1; i <= steps; ++i) {
      x = 0.25 * (1 - std::cos(kPi * static_cast<double>(i) / static_cast<double>(steps)));
      w.SetPose(h, RigidTransform(Eigen::Vector3d(x, 0, 1.0)));
      w.Step();
    }
    StepFor(&w, 0.1);
    const RigidTransform moved =
        upper_in_lower_before.inverse() * w.Pose(lower).inverse() * w.Pose(upper);
    EXPECT_LT(moved.translation().norm(), 1e-4) << "ride " << ride;
    log->push_back(Near("grip force after / weights", w.Grip(grip).force_on_held_T.z() / weight));
    int between = 0;
    for (const Contact& c : w.contacts()) {
      if ((c.a.body == lower && c.b.body == upper) || (c.a.body == upper && c.b.body == lower))
        ++between;
    }
    log->push_back("contacts between them while carried: " + std::to_string(between > 0));
    // Where the rider rests, carried with it: on the upper block's bottom face.
    for (const Contact& c : w.riding_contacts()) {
      const Eigen::Vector3d p_U = w.Pose(upper).inverse() * c.point_T;
      EXPECT_NEAR(p_U.z(), -0.15, 1e-3);
      EXPECT_LT(std::abs(p_U.x()), 0.25 + 1e-3);
      EXPECT_NEAR((w.Pose(upper).rotation().transpose() * c.normal_T).z(),
                  c.a.body == upper ? 1 : -1, 1e-3);
    }
    log->push_back("riding contacts while carried: " +
                   std::to_string(!w.riding_contacts().empty()));
    double z = 1.0;
    bool touched = false;
    while (!touched && z > 0.0) {
      z -= 0.2 * dt;
      w.SetPose(h, RigidTransform(Eigen::Vector3d(x, 0, z)));
      w.Step();
      for (const Contact& c : w.contacts()) touched = touched || c.a.body == 0 || c.b.body == 0;
    }
    log->push_back("riding once the lower block touches the table: " +
                   std::to_string(w.riding(upper)));
    w.Step();
    between = 0;
    for (const Contact& c : w.contacts()) {
      if ((c.a.body == lower && c.b.body == upper) || (c.a.body == upper && c.b.body == lower))
        ++between;
    }
    log->push_back("contacts between them after: " + std::to_string(between > 0));
    EXPECT_GT(z, 0.14);
    return w.Pose(upper);
  };
  std::vector<std::string> riding;
  std::vector<std::string> not_riding;
  const RigidTransform with = run(true, &riding);
  const RigidTransform without = run(false, &not_riding);
  EXPECT_EQ(
      riding,
      (std::vector<std::string>{
          "riding after rest: 1", "stats riding: 1", "grip force at rest / weights: 2.00",
          "grip force after / weights: 2.00", "contacts between them while carried: 0",
          "riding contacts while carried: 1", "riding once the lower block touches the table: 0",
          "contacts between them after: 1"}));
  EXPECT_EQ(
      not_riding,
      (std::vector<std::string>{
          "riding after rest: 0", "stats riding: 0", "grip force at rest / weights: 2.00",
          "grip force after / weights: 2.00", "contacts between them while carried: 1",
          "riding contacts while carried: 0", "riding once the lower block touches the table: 0",
          "contacts between them after: 1"}));
  // Where the upper block ends up is the same either way.
  EXPECT_LT((with.translation() - without.translation()).norm(), 1e-4);
}

// ... but not when the carrier is jerked harder than friction could hold it: 0.5 in in 0.1 s
// peaks at 250 in/s^2, 0.64 g, against the scene's friction 0.3. The ride ends and the block
// slides on the other.
TEST(PhysicsWorldTest, ARiderShakenHarderThanFrictionHoldsLetsGo) {
  PhysicsWorld w(Scene(), WorldSettings{});
  const HeldStack held = HoldAStack(&w, 100.0);
  const BodyId h = held.holder;
  const BodyId lower = held.lower;
  const BodyId upper = held.upper;
  ASSERT_TRUE(w.riding(upper));
  const RigidTransform before = w.Pose(lower).inverse() * w.Pose(upper);
  const long steps = std::lround(0.1 / w.settings().time_step_s);
  bool let_go = false;
  for (long i = 1; i <= steps; ++i) {
    const double x =
        0.25 * (1 - std::cos(kPi * static_cast<double>(i) / static_cast<double>(steps)));
    w.SetPose(h, RigidTransform(Eigen::Vector3d(x, 0, 1.0)));
    w.Step();
    let_go = let_go || !w.riding(upper);
  }
  EXPECT_TRUE(let_go);
  const RigidTransform after = w.Pose(lower).inverse() * w.Pose(upper);
  EXPECT_GT((after.translation() - before.translation()).norm(), 1e-3);
}

// ... and not when a free part rests on the rider: its weight on the rider's joint is a load
// the rider carries, not a shake (a rod hanging on a pin that rides in a held piston, before the
// rod rides too). The part rests there and rides in its turn; the rider rode throughout. Counted
// as a shake, the third block's weight (one block's, against the scene's friction 0.3) ends the
// ride at once. (A part dropped on it is another matter: landing from 0.002 in, the impact
// reached the rider's joint, solved in 10 iterations only, as 0.4 of its weight.)
TEST(PhysicsWorldTest, APartRestingOnARiderWaitsOnItWithoutShakingItLoose) {
  PhysicsWorld w(Scene(), WorldSettings{});
  const HeldStack held = HoldAStack(&w, 100.0);
  ASSERT_TRUE(w.riding(held.upper));
  // On the rider's top.
  const BodyId top =
      w.AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(0.05, 0, 1.6)));
  bool landed = false;
  bool rode_throughout = true;
  const long steps = std::lround(0.4 / w.settings().time_step_s);
  for (long i = 0; i < steps; ++i) {
    w.Step();
    for (const Contact& c : w.contacts()) {
      landed = landed || (c.a.body == top && c.b.body == held.upper && c.distance_in <= 0) ||
               (c.b.body == top && c.a.body == held.upper && c.distance_in <= 0);
    }
    rode_throughout = rode_throughout && w.riding(held.upper);
  }
  EXPECT_TRUE(landed);
  EXPECT_TRUE(rode_throughout);
  EXPECT_TRUE(w.riding(top));
  // Where it landed: 0.3 in above the rider, 0.1 in aside.
  const RigidTransform on = w.Pose(held.upper).inverse() * w.Pose(top);
  EXPECT_LT((on.translation() - Eigen::Vector3d(0.1, 0, 0.3)).norm(), 1e-3);
}

// A rider that leans on the hand holding its carrier (the rod on the pin in the carried piston,
// against a finger) does not collide with the hand while it rides either: they move as one, and
// that contact is kept with the ride's, where it was when the ride began.
TEST(PhysicsWorldTest, ARiderLeaningOnTheHandHoldingItsCarrierRidesClearOfIt) {
  PhysicsWorld w(Scene(), WorldSettings{});
  BoxBodySpec holder;  // a finger as tall as both blocks, beside them on +x
  holder.name = "HAND";
  holder.kind = BodyKind::kKinematic;
  holder.X_TR = RigidTransform(Eigen::Vector3d(0, 0, 1.0));
  holder.boxes.push_back({"FINGER", Eigen::Vector3d(0.1, 0.3, 0.8),
                          RigidTransform(Eigen::Vector3d(0.3, 0, 0.2)), "steel"});
  const BodyId h = w.AddBoxes(holder);
  const BodyId lower =
      w.AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(0, 0, 1.0)));
  // Its +x face 2e-5 in into the finger's (box against box has no points short of touching).
  const BodyId upper =
      w.AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(2e-5, 0, 1.3)));
  w.SetCollisionEnabled(h, lower, false);
  w.SetSleepAllowed(lower, false);
  w.AddGrip(h, lower, RigidTransform(Eigen::Vector3d(0, 0, 1.0)), {100.0, 1.0});
  const auto touch_hand = [&](const std::vector<Contact>& cs) {
    return std::count_if(cs.begin(), cs.end(), [&](const Contact& c) {
      return (c.a.body == h && c.b.body == upper) || (c.a.body == upper && c.b.body == h);
    });
  };
  w.Step();
  EXPECT_GT(touch_hand(w.contacts()), 0);
  StepFor(&w, 0.4);
  ASSERT_TRUE(w.riding(upper));
  EXPECT_EQ(touch_hand(w.contacts()), 0);
  EXPECT_GT(touch_hand(w.riding_contacts()), 0);
  EXPECT_EQ(w.stats().manifolds, 0);  // nothing solved between the three
}

// A part resting on a clamped (kinematic) part rides with it too, and may sleep there as it
// would on any kinematic body: moving the carrier wakes it, and it follows.
TEST(PhysicsWorldTest, ARiderOfAClampedPartFollowsItWhenItMoves) {
  const auto run = [](bool ride, bool* rode) {
    WorldSettings ws;
    ws.ride_with_carrier = ride;
    PhysicsWorld w(Scene(), ws);
    const BodyId lower =
        w.AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(0, 0, 1.0)));
    w.SetKind(lower, BodyKind::kKinematic);
    const BodyId upper =
        w.AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(-0.05, 0, 1.3)));
    StepFor(&w, 0.6);
    *rode = w.riding(upper);
    // Raised 0.2 in and turned 0.1 rad about x in 1 s, smoothly.
    const double dt = w.settings().time_step_s;
    const long steps = std::lround(1.0 / dt);
    for (long i = 1; i <= steps; ++i) {
      const double s =
          0.5 * (1 - std::cos(kPi * static_cast<double>(i) / static_cast<double>(steps)));
      w.SetPose(lower, RigidTransform(Eigen::AngleAxisd(0.1 * s, Eigen::Vector3d::UnitX()).matrix(),
                                      Eigen::Vector3d(0, 0, 1.0 + 0.2 * s)));
      w.Step();
    }
    StepFor(&w, 0.1);
    return w.Pose(lower).inverse() * w.Pose(upper);
  };
  bool rode = false;
  const RigidTransform with = run(true, &rode);
  EXPECT_TRUE(rode);
  const RigidTransform without = run(false, &rode);
  EXPECT_FALSE(rode);
  // On it, where it was put (0.3 in above, 0.05 in aside), either way.
  EXPECT_LT((with.translation() - Eigen::Vector3d(-0.05, 0, 0.3)).norm(), 1e-4);
  EXPECT_LT((without.translation() - Eigen::Vector3d(-0.05, 0, 0.3)).norm(), 1e-4);
}

TEST(PhysicsWorldTest, SameInputsGiveBitIdenticalTrajectories) {
  auto run = [] {
    PhysicsWorld w(Scene(), WorldSettings{});
    AddTable(&w);
    const BodyId block = w.AddPart(Scene().FindPart("BLOCK"),
                                   RigidTransform::FromAnglesOffset({0.1, 0.2, 0.3}, {0, 0, 0.5}));
    std::vector<double> out;
    for (int i = 0; i < 400; ++i) {
      w.ApplyForce(block, Eigen::Vector3d(0.01 * std::sin(i * 0.1), 0, 0));
      w.Step();
      const RigidTransform X = w.Pose(block);
      out.insert(out.end(), X.translation().data(), X.translation().data() + 3);
    }
    return out;
  };
  const std::vector<double> a = run();
  const std::vector<double> b = run();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

TEST(PhysicsWorldTest, KinematicBodiesMoveWhereTheyAreSet) {
  PhysicsWorld w(Scene(), WorldSettings{});
  const BodyId block =
      w.AddPart(Scene().FindPart("BLOCK"), RigidTransform(Eigen::Vector3d(0, 0, 2)));
  w.SetKind(block, BodyKind::kKinematic);
  const RigidTransform X = RigidTransform::FromAnglesOffset({0, 0, 0.5}, {1, 2, 3});
  w.SetPose(block, X);
  w.Step();
  EXPECT_TRUE(w.Pose(block).IsApprox(X, 1e-12));
  w.SetKind(block, BodyKind::kDynamic);
  StepFor(&w, 0.05);
  EXPECT_LT(w.Pose(block).translation().z(), 3.0);  // falls once dynamic again
}

}  // namespace
}  // namespace lama::physics
