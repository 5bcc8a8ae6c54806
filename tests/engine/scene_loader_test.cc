#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>

#include "engine/common/error.h"
#include "engine/common/units.h"
#include "engine/model/loader.h"

namespace lama {
namespace {

std::string Source(const std::string& rel) { return std::string(LAMA_SOURCE_DIR) + "/" + rel; }

// Expects loading `yaml` to throw InputError at line:col with `fragment` in the message.
void ExpectError(const std::string& yaml, int line, int col, const std::string& fragment) {
  try {
    LoadSceneText(yaml, "inline.yaml");
    ADD_FAILURE() << "expected an error containing: " << fragment;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().col, col) << e.what();
    EXPECT_NE(e.message().find(fragment), std::string::npos) << e.what();
  }
}

constexpr const char* kHeader =
    "materials: {m: {density: 1}}\nparts:\n  - name: A\n    material: m\n";

TEST(SceneLoaderTest, LoadsThePistonParts) {
  const SceneModel s = LoadScene(Source("scenes/enya15_parts.yaml"));
  ASSERT_EQ(s.parts.size(), 3u);
  const Part& rod = s.part(s.FindPart("ROD"));
  EXPECT_EQ(rod.name, "PISTON-ROD");
  EXPECT_EQ(rod.components.size(), 5u);
  EXPECT_EQ(rod.FindComponent("SMALL-END-HOLE"), rod.FindComponent("PIN-END-HOLE"));
  // The pin's radial clearance in the rod's small-end hole is 0.0005 in (thesis I.1).
  const Part& pin = s.part(s.FindPart("PIN"));
  const double hole = rod.component(rod.FindComponent("PIN-END-HOLE")).primitive.radius;
  EXPECT_NEAR(hole - pin.component(0).primitive.radius, 0.0005, 1e-12);
  // The piston has its pin-hole and a cavity of two cylindrical holes and a cuboid (Fig 2.1).
  const Part& piston = s.part(s.FindPart("PISTON"));
  int cyl_holes = 0, box_holes = 0;
  for (const Component& c : piston.components) {
    cyl_holes += c.primitive.type == PrimitiveType::kCylinderHole;
    box_holes += c.primitive.type == PrimitiveType::kCuboidHole;
  }
  EXPECT_EQ(cyl_holes, 3);  // pin-hole + two cavity cylinders
  EXPECT_EQ(box_holes, 1);
  // Masses come from the densities: the pin is steel, about 1.4 g.
  EXPECT_NEAR(s.PartMass(s.FindPart("PIN")).mass_kg,
              kPi * 0.0805 * 0.0805 * 0.55 * kCubicCmPerCubicInch * 7.85 / 1000, 1e-12);
}

TEST(SceneLoaderTest, IncludesAndPlacements) {
  const SceneModel s = LoadScene(Source("scenes/piston_start.yaml"));
  EXPECT_EQ(s.parts.size(), 3u);
  ASSERT_TRUE(s.vise.has_value());
  EXPECT_EQ(s.placements.size(), 3u);
  // The pin lies on the table: AGAINST (SIDE) (TABLE TOP) puts its axis a radius above the top.
  const Placement* pin = s.PlacementOf(s.FindPart("PIN"));
  ASSERT_NE(pin, nullptr);
  EXPECT_NEAR(pin->X_FP.translation().z(), 0.0805, 1e-12);
  EXPECT_NEAR(pin->X_FP.rotation().col(2).z(), 0.0, 1e-12);
  EXPECT_NEAR(pin->X_FP.translation().x(), 0.0, 1e-12);
  EXPECT_NEAR(pin->X_FP.translation().y(), -1.5, 1e-12);
  // The piston stands on its crown (TOP against the table): its z axis points down.
  const Placement* piston = s.PlacementOf(s.FindPart("PISTON"));
  EXPECT_NEAR(piston->X_FP.rotation().col(2).z(), -1.0, 1e-12);
  EXPECT_NEAR(piston->X_FP.translation().z(), 0.275, 1e-12);
  EXPECT_NEAR(piston->uncertainty.angle, Degrees(1), 1e-15);
}

TEST(SceneLoaderTest, MillimetersAndAngleUnits) {
  const SceneModel s = LoadSceneText(R"(
units: mm
materials: {m: {density: 1}}
parts:
  - name: A
    material: m
    components:
      - {name: B, type: cuboid, size: [25.4, 12.7, 1 in]}
      - {name: C, type: cylinder, radius: 2.54, length: 25.4,
         link: {to: B, offset: [0, 0, 25.4], angles: [90 deg, -pi/2, 0.25 rad]}}
)",
                                     "mm.yaml");
  const Part& a = s.part(0);
  EXPECT_NEAR(a.component(0).primitive.size.x(), 1.0, 1e-15);
  EXPECT_NEAR(a.component(0).primitive.size.y(), 0.5, 1e-15);
  EXPECT_NEAR(a.component(0).primitive.size.z(), 1.0, 1e-15);
  EXPECT_NEAR(a.component(1).primitive.radius, 0.1, 1e-15);
  EXPECT_NEAR(a.component(1).X_parent_C.translation().z(), 1.0, 1e-15);
  const Eigen::Matrix3d R = RotationFromAngles(kPi / 2, -kPi / 2, 0.25);
  EXPECT_LT((a.component(1).X_parent_C.rotation() - R).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SceneLoaderTest, APartWhoseHolesRemoveEverythingIsRefused) {
  // Four holes, each full along x only (so each is accepted), that together leave nothing.
  std::string yaml = std::string(kHeader) + "    components:\n" +
                     "      - {name: CUBE, type: cuboid, size: [1, 1, 1]}\n";
  int k = 0;
  for (const char* yz : {"0.2, 0.2", "0.2, -0.2", "-0.2, 0.2", "-0.2, -0.2"}) {
    yaml += "      - {name: H" + std::to_string(k++) +
            ", type: cuboid-hole, size: [1, 0.6, 0.6], link: {to: CUBE, offset: [0, " + yz +
            "]}}\n";
  }
  ExpectError(yaml, 3, 5, "part A has no material left");
}

TEST(SceneLoaderTest, LocatedErrors) {
  const std::string h = kHeader;
  ExpectError(h + "    components: [{name: X, type: cone, size: [1, 1, 1]}]\n", 5, 34,
              "unknown primitive type 'cone'");
  ExpectError(h + "    components: [{name: X, type: cuboid, size: [1, -1, 1]}]\n", 5, 52,
              "expected a positive length, got a negative value");
  ExpectError(h + "    components: [{name: X, type: cylinder, radius: 1}]\n", 5, 18,
              "missing key 'length'");
  ExpectError(h + "    components: [{name: X, type: cylinder, radius: 1, length: .inf}]\n", 5, 63,
              "finite");
  ExpectError(h + "    components:\n      - {name: X, type: cuboid, size: [1, 1, 1]}\n"
                  "      - {name: Y, type: cuboid, size: [1, 1, 1], link: {to: Q}}\n",
              7, 61, "link to a component that does not exist: Q");
  ExpectError(h + "    components:\n      - {name: X, type: cuboid, size: [1, 1, 1]}\n"
                  "      - {name: Y, type: cuboid, size: [1, 1, 1], link: {to: Y}}\n",
              7, 61, "cannot be placed relative to itself");
  ExpectError(h + "    components: [{name: X, type: cuboid-hole, size: [1, 1, 1]}]\n", 5, 18,
              "is a hole");
  ExpectError("parts: [{name: A, components: [{name: X, type: cuboid, size: [1, 1, 1]}]}]\n", 1, 32,
              "has no material");
  // A length beyond any workcell (a typo, or millimetres in an inch file) is refused at the value,
  // before its volume overflows the mass.
  ExpectError(h + "    components: [{name: X, type: cylinder, radius: 1e160, length: 1}]\n", 5, 52,
              "radius of X: 1e160 is beyond any workcell (at most 10000 in in size)");
  // An unknown material is reported where it is written.
  ExpectError(
      "materials: {m: {density: 1}}\nparts:\n  - name: A\n    material: n\n"
      "    components: [{name: X, type: cuboid, size: [1, 1, 1]}]\n",
      4, 15, "unknown material 'n' for part A");
}

// An include naming a directory, and an include cycle, are errors at the include's entry.
TEST(SceneLoaderTest, IncludeErrorsAreLocatedAtTheEntry) {
  const std::filesystem::path dir = std::filesystem::path(LAMA_BINARY_DIR) / "tmp" / "includes";
  std::filesystem::create_directories(dir / "sub");
  std::ofstream(dir / "a.yaml") << "include: [b.yaml]\n";
  std::ofstream(dir / "b.yaml") << "materials: {m: {density: 1}}\ninclude:\n  - a.yaml\n";
  std::ofstream(dir / "d.yaml") << "include: sub\n";
  try {
    LoadScene((dir / "a.yaml").string());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, (dir / "b.yaml").string());
    EXPECT_EQ(e.where().line, 3);
    EXPECT_NE(
        e.message().find("includes " + (dir / "a.yaml").string() + ", which is already being read"),
        std::string::npos)
        << e.what();
  }
  try {
    LoadScene((dir / "d.yaml").string());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 1);
    EXPECT_EQ(e.where().col, 10);
    EXPECT_NE(e.message().find("is a directory, expected a YAML file"), std::string::npos)
        << e.what();
  }
}

TEST(SceneLoaderTest, ChamferedCylinders) {
  const std::string h = kHeader;
  const SceneModel s = LoadSceneText(h + "    components: [{name: P, type: cylinder, radius: 0.08, "
                                         "length: 0.5, chamfer: 0.25 mm}]\n",
                                     "inline.yaml");
  const Primitive& p = s.parts[0].components[0].primitive;
  EXPECT_NEAR(p.chamfer, 0.25 / 25.4, 1e-15);
  // The volume loses the two rings between the cylinder and the cones, checked by slices.
  double v = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double z = -0.25 + (i + 0.5) * 0.5 / n;
    const double rho = std::min(0.08, 0.08 + 0.25 - p.chamfer - std::abs(z));
    v += kPi * rho * rho * 0.5 / n;
  }
  EXPECT_NEAR(p.Volume(), v, 1e-9);
  EXPECT_LT(p.Volume(), kPi * 0.08 * 0.08 * 0.5);
  EXPECT_TRUE(p.ContainsPoint({0.07, 0, 0.2}));
  EXPECT_FALSE(p.ContainsPoint({0.079, 0, 0.249}));  // cut off by the chamfer
  EXPECT_TRUE(p.ContainsPoint({0.0, 0.07, -0.249}));

  ExpectError(h + "    components: [{name: X, type: cuboid, size: [1, 1, 1], chamfer: 0.1}]\n", 5,
              68, "chamfer is for cylinders");
  ExpectError(h + "    components: [{name: X, type: cylinder, radius: 0.1, length: 1, chamfer: "
                  "0.1}]\n",
              5, 77, "expected less than the radius 0.1");
  ExpectError(h + "    components: [{name: X, type: cylinder, radius: 1, length: 0.1, chamfer: "
                  "0.05}]\n",
              5, 77, "expected less than half the length 0.05");
  ExpectError(
      h + "    components: [{name: X, type: cylinder, radius: 1, length: 1, chamfer: -1}]\n", 5, 75,
      "expected a length of 0 or more");
  ExpectError(h + "    components:\n      - {name: X, type: cylinder, radius: 1, length: 1}\n"
                  "      - {name: H, type: cylinder-hole, radius: 0.5, length: 1, chamfer: 0.1, "
                  "link: {to: X}}\n",
              7, 73, "chamfer is for solid cylinders");
}

// A block with a bore along x through a cavity in its middle: the bore's mouths into the cavity
// are at x = -0.2 and 0.2.
std::string BlockWithBore(const std::string& chamfer,
                          const std::string& cavity = "[0.4, 0.3, 0.3], link: {to: X}") {
  return std::string(kHeader) +
         "    components:\n"
         "      - {name: X, type: cuboid, size: [1, 0.4, 0.4]}\n"
         "      - {name: H, type: cylinder-hole, radius: 0.05, length: 1, " +
         chamfer +
         "link: {to: X, angles: [0, pi/2, 0]}}\n"
         "      - {name: C, type: cuboid-hole, size: " +
         cavity + "}\n";
}

TEST(SceneLoaderTest, MouthChamfers) {
  const SceneModel plain = LoadSceneText(BlockWithBore(""), "inline.yaml");
  const std::vector<HoleMouth> mouths = InnerMouths(plain.parts[0], 1);
  ASSERT_EQ(mouths.size(), 2u);
  EXPECT_NEAR(mouths[0].z, -0.2, 1e-12);
  EXPECT_EQ(mouths[0].open, 1.0);  // the cavity lies towards +z of the hole
  EXPECT_NEAR(mouths[0].bore, 0.3, 1e-12);
  EXPECT_NEAR(mouths[1].z, 0.2, 1e-12);
  EXPECT_EQ(mouths[1].open, -1.0);
  EXPECT_TRUE(ChamferedMouths(plain.parts[0], 1).empty());

  const SceneModel all = LoadSceneText(BlockWithBore("mouth_chamfer: 0.02, "), "inline.yaml");
  EXPECT_EQ(all.parts[0].components[1].primitive.mouth_chamfer, 0.02);
  EXPECT_EQ(ChamferedMouths(all.parts[0], 1).size(), 2u);
  // Each chamfer takes off the ring between the cone and the bore: pi (r c^2 + c^3 / 3).
  auto mass = [](const SceneModel& s) {
    return s.parts[0].ComputeMass([](const std::string&) { return 1.0; }).mass_kg;
  };
  const double ring = kPi * (0.05 * 0.02 * 0.02 + 0.02 * 0.02 * 0.02 / 3) * kCubicCmPerCubicInch /
                      1000.0;  // kg at 1 g/cm^3
  EXPECT_NEAR(mass(plain) - mass(all), 2 * ring, 1e-12);

  const SceneModel one =
      LoadSceneText(BlockWithBore("mouth_chamfer: {size: 0.02, at: [0.2]}, "), "inline.yaml");
  const std::vector<HoleMouth> chosen = ChamferedMouths(one.parts[0], 1);
  ASSERT_EQ(chosen.size(), 1u);
  EXPECT_NEAR(chosen[0].z, 0.2, 1e-12);
  EXPECT_NEAR(mass(plain) - mass(one), ring, 1e-12);
  const SceneModel again = LoadSceneText(SaveSceneYaml(one), "saved.yaml");
  EXPECT_EQ(again.parts[0].components[1].primitive.mouth_chamfer_at,
            one.parts[0].components[1].primitive.mouth_chamfer_at);

  ExpectError(BlockWithBore("mouth_chamfer: {size: 0.02, at: [0.1]}, "), 7, 98,
              "no mouth at z 0.1 of the hole (its mouths are at -0.2, 0.2)");
  ExpectError(BlockWithBore("mouth_chamfer: -0.01, "), 7, 80, "expected a length of 0 or more");
  ExpectError(BlockWithBore("mouth_chamfer: 0.05, "), 7, 80, "expected less than the radius 0.05");
  // A cavity 0.03 in from the block's end leaves a bore too short for the chamfer.
  ExpectError(BlockWithBore("mouth_chamfer: 0.04, ",
                            "[0.2, 0.3, 0.3], link: {to: X, offset: "
                            "[0.37, 0, 0]}"),
              7, 80, "expected less than the bore it opens 0.03 long");
  ExpectError(std::string(kHeader) +
                  "    components:\n      - {name: X, type: cuboid, size: [1, 0.4, 0.4]}\n"
                  "      - {name: H, type: cylinder-hole, radius: 0.05, length: 1, "
                  "mouth_chamfer: 0.01, link: {to: X, angles: [0, pi/2, 0]}}\n",
              7, 80, "the hole opens into no other hole of its host");
  ExpectError(std::string(kHeader) +
                  "    components: [{name: X, type: cylinder, radius: 0.1, length: 1, "
                  "mouth_chamfer: 0.01}]\n",
              5, 83, "(a solid cylinder takes chamfer)");
}

TEST(SceneLoaderTest, ConstraintErrorsPointIntoTheString) {
  const std::string h = kHeader;
  ExpectError(h + "    components:\n      - {name: X, type: cuboid, size: [1, 1, 1]}\n"
                  "      - {name: Y, type: cuboid, size: [1, 1, 1],\n"
                  "         constraints: [\"(AGAINST (Y BOTTOM) (X TOPP))\"]}\n",
              8, 48, "unknown feature TOPP of X");
  ExpectError(h + "    components:\n      - {name: X, type: cuboid, size: [1, 1, 1]}\n"
                  "      - {name: Y, type: cuboid, size: [1, 1, 1],\n"
                  "         constraints: [\"(TOUCHING (Y BOTTOM) (X TOP))\"]}\n",
              8, 26, "unknown constraint TOUCHING");
}

TEST(SceneLoaderTest, MissingFile) {
  try {
    LoadScene("/nonexistent/scene.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "/nonexistent/scene.yaml");
    EXPECT_NE(e.message().find("no such file"), std::string::npos);
  }
}

TEST(SceneLoaderTest, AliasBombIsRefusedQuickly) {
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  char prev = 'a';
  for (char c = 'b'; c <= 'k'; ++c) {
    bomb += std::string(1, c) + ": &" + c + " [";
    for (int i = 0; i < 10; ++i) bomb += std::string(i ? ", *" : "*") + prev;
    bomb += "]\n";
    prev = c;
  }
  bomb += "parts: *k\n";
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(LoadSceneText(bomb, "bomb.yaml"), InputError);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

// yaml-cpp keeps the first of two values under one key and drops the second without a word: a
// key written twice is refused at the second, naming the first, in block and flow mappings.
TEST(SceneLoaderTest, AKeyWrittenTwiceIsRefused) {
  const std::string h = kHeader;
  ExpectError(h + "    components:\n      - name: X\n        type: cylinder\n        radius: 0.1\n"
                  "        length: 1\n        radius: 0.2\n",
              10, 9, "duplicate key 'radius' in this mapping (first at line 8, column 9)");
  ExpectError(h + "    components: [{name: X, type: cuboid, size: [1, 1, 1], name: Y}]\n", 5, 59,
              "duplicate key 'name'");
  ExpectError("parts: []\nmaterials: {}\nparts: []\n", 3, 1, "duplicate key 'parts'");
  // The same key in two different mappings is fine.
  EXPECT_NO_THROW(
      LoadSceneText("materials: {m: {density: 1}, n: {density: 2}}\nparts:\n"
                    "  - name: A\n    material: m\n"
                    "    components: [{name: X, type: cuboid, size: [1, 1, 1]}]\n",
                    "inline.yaml"));
}

TEST(SceneLoaderTest, SaveThenLoadGivesTheSameModel) {
  const SceneModel a = LoadScene(Source("scenes/piston_start.yaml"));
  const std::string text = SaveSceneYaml(a);
  const SceneModel b = LoadSceneText(text, "saved.yaml");
  ASSERT_EQ(a.parts.size(), b.parts.size());
  for (std::size_t p = 0; p < a.parts.size(); ++p) {
    const Part& pa = a.parts[p];
    const Part& pb = b.parts[p];
    EXPECT_EQ(pa.name, pb.name);
    EXPECT_EQ(pa.aliases, pb.aliases);
    EXPECT_EQ(pa.material, pb.material);
    ASSERT_EQ(pa.components.size(), pb.components.size());
    for (std::size_t i = 0; i < pa.components.size(); ++i) {
      const Component& ca = pa.components[i];
      const Component& cb = pb.components[i];
      EXPECT_EQ(ca.name, cb.name);
      EXPECT_EQ(ca.primitive.type, cb.primitive.type);
      EXPECT_EQ(ca.primitive.size, cb.primitive.size);
      EXPECT_EQ(ca.primitive.radius, cb.primitive.radius);
      EXPECT_EQ(ca.primitive.length, cb.primitive.length);
      EXPECT_EQ(ca.primitive.chamfer, cb.primitive.chamfer);
      EXPECT_EQ(ca.parent, cb.parent);
      EXPECT_TRUE(ca.X_PC.IsApprox(cb.X_PC, 1e-14)) << ca.name;
    }
  }
  ASSERT_EQ(a.placements.size(), b.placements.size());
  for (std::size_t i = 0; i < a.placements.size(); ++i) {
    EXPECT_EQ(a.placements[i].part, b.placements[i].part);
    EXPECT_TRUE(a.placements[i].X_FP.IsApprox(b.placements[i].X_FP, 1e-14));
    EXPECT_EQ(a.placements[i].uncertainty.angle, b.placements[i].uncertainty.angle);
  }
  EXPECT_EQ(a.fixtures.size(), b.fixtures.size());
  EXPECT_EQ(a.friction.size(), b.friction.size());
  EXPECT_EQ(a.vise->pivot_T, b.vise->pivot_T);
  // Saving again gives the same text: the writer is stable.
  EXPECT_EQ(SaveSceneYaml(b), text);
}

TEST(RobotLoaderTest, LittleRobot) {
  const RobotModel r = LoadRobot(Source("robots/little_robot.yaml"));
  EXPECT_TRUE(r.HasAxis(Axis::kX) && r.HasAxis(Axis::kVRY) && r.HasAxis(Axis::kVG));
  EXPECT_FALSE(r.HasAxis(Axis::kRX));
  EXPECT_FALSE(r.HasAxis(Axis::kRY));
  EXPECT_DOUBLE_EQ(r.axis(Axis::kX).accuracy, 0.005);  // thesis I.1
  EXPECT_DOUBLE_EQ(r.axis(Axis::kX).resolution, 0.001);
  EXPECT_NEAR(r.axis(Axis::kVRY).max, kPi / 2, 1e-15);
  EXPECT_TRUE(r.Parameter("detect-contact").has_value());
  EXPECT_LT(*r.Parameter("detect-contact"), *r.Parameter("emergency-stop"));
}

// The grip model shared by the simulator and the feedback planner (docs/physics.md, Grasping).
TEST(RobotLoaderTest, TheFingerPatchIsWhereThePartMeetsTheFaces) {
  const RobotModel r = LoadRobot(Source("robots/little_robot.yaml"));
  const SceneModel s = LoadScene(Source("scenes/enya15_parts.yaml"));
  const Part& pin = s.part(s.FindPart("PISTON-PIN"));
  const double radius = pin.component(0).primitive.radius;
  const double length = pin.component(0).primitive.length;
  ASSERT_GT(length, r.hand.finger_size.y());
  // Lying across the fingers' width (its axis along H's y), its axis 0.05 in above their tips:
  // the faces' whole width, and from the tips up to the pin's top.
  const RigidTransform X_HP(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).matrix(),
                            Eigen::Vector3d(0, 0, 0.05));
  const FingerPatch f = FingerPatchOf(r.hand, pin, X_HP);
  EXPECT_NEAR(f.lo_H.z(), 0.05 - radius, 1e-12);
  EXPECT_NEAR(f.hi_H.y() - f.lo_H.y(), length, 1e-12);
  EXPECT_NEAR(f.width(), r.hand.finger_size.y(), 1e-12);
  EXPECT_NEAR(f.height(), 0.05 + radius, 1e-12);
  EXPECT_NEAR(f.center_H().z(), (0.05 + radius) / 2, 1e-12);
  EXPECT_NEAR(f.TurningTorque(0.2, 10.0), 2 * 0.2 * 10.0 * (f.width() + f.height()) / 6, 1e-12);
  // Held below the tips, the part meets no face: the patch is the smallest there is.
  const FingerPatch below = FingerPatchOf(r.hand, pin, RigidTransform(Eigen::Vector3d(0, 0, -1.0)));
  EXPECT_DOUBLE_EQ(below.height(), 1e-3);
}

TEST(ScenarioLoaderTest, PistonAssembly) {
  const Scenario s = LoadScenario(Source("scenarios/piston_assembly.yaml"));
  ASSERT_EQ(s.description.size(), 3u);
  EXPECT_EQ(s.description[0].op, "INSERT");
  ASSERT_TRUE(s.plan.has_value());
  EXPECT_EQ(s.plan->size(), 13u);
  EXPECT_EQ((*s.plan)[1].op, "PLACE-IN-VISE");
  EXPECT_EQ(s.goal.size(), 2u);
  EXPECT_EQ(s.goal[0].Head(), "FITS-IN");
  // Locations point into the scenario file.
  EXPECT_EQ(s.description[0].loc.file, Source("scenarios/piston_assembly.yaml"));
  EXPECT_GT(s.description[1].loc.line, s.description[0].loc.line);
}

// A scenario file in the build tree, from rod_over_pin's scene and the Little Robot, with
// `rest` after them (a description, a goal).
Scenario LoadRodOverPinScenario(const std::string& name, const std::string& rest) {
  const std::filesystem::path dir = std::filesystem::path(LAMA_BINARY_DIR) / "tmp" / name;
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "s.yaml").string();
  std::ofstream(path) << "lama: scenario\nscene: " << Source("scenes/rod_over_pin.yaml")
                      << "\nrobot: " << Source("robots/little_robot.yaml") << "\n"
                      << rest;
  return LoadScenario(path);
}

// Each text, loaded, fails at (line, col) with a message holding the fragment.
struct LoadFailure {
  std::string text;
  int col;
  std::string fragment;
};
void ExpectLoadFailures(const std::function<Scenario(const std::string&)>& load, int line,
                        const std::vector<LoadFailure>& failures) {
  for (const LoadFailure& f : failures) {
    try {
      load(f.text);
      ADD_FAILURE() << f.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().line, line) << e.what();
      EXPECT_EQ(e.where().col, f.col) << e.what();
      EXPECT_NE(e.message().find(f.fragment), std::string::npos) << e.what();
    }
  }
}

// A goal is evaluated on the true final poses at the end of a run; what that cannot evaluate is
// refused when the scenario is read, at the offending place.
TEST(ScenarioLoaderTest, GoalsAreCheckedWhenRead) {
  const auto load = [](const std::string& goal) {
    return LoadRodOverPinScenario(
        "goals",
        "description: '(INSERT OBJ1: [PISTON-PIN] OBJ2: [ROD SMALL-END-HOLE])'\ngoal:\n  - " +
            goal + "\n");
  };
  EXPECT_EQ(load("(PARTLY (FITS-IN [PISTON-PIN] [ROD SMALL-END-HOLE]) 0.1 0.2)").goal.size(), 1u);
  ExpectLoadFailures(
      load, 6,
      {
          {"(FITS-IN OBJ1 OBJ2)", 14, "FITS-IN: expected an object reference [PART]"},
          {"(FITS-IN [PISTON-PIN] [NO-SUCH])", 28, "unknown part NO-SUCH"},
          {"(PARTLY (FITS-IN [PISTON-PIN] [ROD SMALL-END-HOLE]) -1)", 57,
           "PARTLY: expected a depth in inches, zero or more"},
          {"(PARTLY (FITS-IN [PISTON-PIN] [ROD SMALL-END-HOLE]) 0.3 0.2)", 61,
           "the greatest depth is less than the least"},
          {"(AGAINST ([PISTON-PIN] TOP) ([ROD] BOTTOM))", 5,
           "a goal is checked on the final poses: expected FITS-IN, PARTLY, AND, OR or NOT"},
      });
}

// A symbol inside a description's SUCH-THAT must mean something: an argument the operation has,
// a direction, a unit, or an object of the scene. The planner reads only what it knows, so a
// misspelt one was ignored.
TEST(ScenarioLoaderTest, SuchThatSymbolsAreChecked) {
  const auto load = [](const std::string& op) {
    return LoadRodOverPinScenario("such_that", "description: '" + op + "'\n");
  };
  EXPECT_NO_THROW(
      load("(INSERT OBJ1: [PISTON-PIN] OBJ2: [ROD SMALL-END-HOLE] SUCH-THAT: (PARTLY (FITS-IN OBJ1 "
           "OBJ2) 0.1))"));
  EXPECT_NO_THROW(load("(GRASP OBJ: [ROD] SUCH-THAT: (FACING+ ([ROD-BAR] TOP) UP))"));
  EXPECT_NO_THROW(load("(GRASP OBJ: [ROD] SUCH-THAT: (ABOVE ROD PISTON-PIN))"));
  EXPECT_NO_THROW(
      load("(INSERT OBJ1: [PISTON-PIN] OBJ2: [ROD SMALL-END-HOLE] SUCH-THAT: (CLEARANCE < 0.01))"));
  // Columns in the file: the description's text starts at column 15.
  ExpectLoadFailures(
      load, 4,
      {
          {"(INSERT OBJ1: [PISTON-PIN] OBJ2: [ROD] SUCH-THAT: (PARTLY (FITS-IN FOO OBJ2)))", 82,
           "unknown symbol FOO in SUCH-THAT: expected an argument of the operation (OBJ1, OBJ2)"},
          {"(INSERT OBJ1: [PISTON-PIN] OBJ2: [ROD] SUCH-THAT: (FITS-IN OBJ1 OBJ3))", 79,
           "unknown symbol OBJ3"},
          {"(GRASP OBJ: [ROD] SUCH-THAT: (FITS-IN OBJ1 OBJ))", 53,
           "this operation has no argument OBJ1 (it has OBJ)"},
          {"(GRASP OBJ: [ROD] SUCH-THAT: (FACING+ ([ROD-BAR] TOP) UPP))", 69, "unknown symbol UPP"},
      });
}

// The hand's start and the vise's angle are the robot's axes at the start of a run: outside the
// robot's travel, the scenario is refused at the value.
TEST(ScenarioLoaderTest, TheStartIsWithinTheRobotsTravel) {
  const std::filesystem::path dir = std::filesystem::path(LAMA_BINARY_DIR) / "tmp" / "travel";
  std::filesystem::create_directories(dir);
  std::ifstream in(Source("scenes/rod_over_pin.yaml"));
  const std::string scene((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto load = [&](const std::string& from, const std::string& to) {
    std::string text = scene;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    text.replace(text.find("include: [enya15_parts.yaml, little_robot_cell.yaml]"),
                 std::string("include: [enya15_parts.yaml, little_robot_cell.yaml]").size(),
                 "include: [" + Source("scenes/enya15_parts.yaml") + ", " +
                     Source("scenes/little_robot_cell.yaml") + "]");
    std::ofstream(dir / "scene.yaml") << text;
    const std::string path = (dir / "s.yaml").string();
    std::ofstream(path)
        << "lama: scenario\nscene: scene.yaml\nrobot: " << Source("robots/little_robot.yaml")
        << "\ndescription: '(INSERT OBJ1: [PISTON-PIN] OBJ2: [ROD SMALL-END-HOLE])'\n";
    return LoadScenario(path);
  };
  EXPECT_NO_THROW(load("angle: 0 deg", "angle: 10 deg"));
  const auto expect = [&](const std::string& from, const std::string& to, int line,
                          const std::string& fragment) {
    try {
      load(from, to);
      ADD_FAILURE() << to;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().line, line) << e.what();
      EXPECT_NE(e.message().find(fragment), std::string::npos) << e.what();
    }
  };
  expect("position: [2.48, 0.0, 1.844]", "position: [2.48, 0.0, 9.844]", 18,
         "the hand's z 9.844 in is outside the robot's travel of axis Z: [0, 4] in");
  expect("angle: 0 deg", "angle: 30", 11,
         "the vise's angle (radians unless written deg) 1718.87 deg is outside the robot's "
         "travel of axis VRY: [-90, 90] deg");
}

}  // namespace
}  // namespace lama
