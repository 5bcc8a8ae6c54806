// Stability by physics (thesis Fig 6.2): the piston settled on the clamped pin in the Bullet world.

#include <gtest/gtest.h>

#include "engine/common/units.h"
#include "engine/model/loader.h"
#include "planner/assembly/stability.h"

namespace lama::assembly {
namespace {

SettleQuery PistonOnPin(const Scenario& s) {
  SettleQuery q;
  q.peg_part = s.scene.FindPart("PISTON-PIN");
  q.hole_part = s.scene.FindPart("PISTON");
  q.hole_comp = s.scene.part(q.hole_part).FindComponent("PIN-HOLE");
  return q;
}

// Put on the horizontal pin as the hand holds it (crown down), and 5 degrees off (the piston's
// declared angular uncertainty), the piston stays; upside down and 5 degrees off, it turns over.
TEST(StabilityTest, PistonOnAHorizontalPin) {
  const Scenario s = LoadScenario(std::string(LAMA_SOURCE_DIR) + "/scenarios/piston_assembly.yaml");
  SettleQuery q = PistonOnPin(s);
  q.roll = Degrees(5);
  const SettleResult held = SettleOnPin(s.scene, q);
  EXPECT_LT(held.turn_rad, Degrees(10)) << held.ToString();
  q.roll = Degrees(180 + 5);
  const SettleResult over = SettleOnPin(s.scene, q);
  EXPECT_GT(over.turn_rad, Degrees(30)) << over.ToString();
  // With the pin's friction (mu 0.15), the upside-down piston stays balanced: its center of mass
  // is 0.064 in above the pin's axis, so 5 deg off gives a torque that friction on the 0.081 in
  // pin holds. That is why SettleQuery leaves friction out by default.
  q.friction_scale = 1.0;
  const SettleResult balanced = SettleOnPin(s.scene, q);
  EXPECT_LT(balanced.turn_rad, Degrees(5)) << balanced.ToString();
  std::cout << "held: " << held.ToString() << "\nupside down: " << over.ToString()
            << "\nupside down, with friction: " << balanced.ToString() << "\n";
}

// The planner with physics deciding stability gives Fig 1.8 again, and still refuses the piston
// standing cavity down (it turns over on the pin when let go).
TEST(StabilityTest, PlannerWithPhysics) {
  const OperatorLibrary ops =
      LoadOperators(std::string(LAMA_SOURCE_DIR) + "/scenarios/operators/assembly_operators.lisp");
  const Scenario s = LoadScenario(std::string(LAMA_SOURCE_DIR) + "/scenarios/piston_assembly.yaml");
  PlanOptions o;
  o.settle = BulletSettle(s.scene);
  const PlanResult r = PlanAssembly(s, ops, o);
  ASSERT_TRUE(r.feasible) << r.reason;
  EXPECT_EQ(r.steps.size(), 13u);
  bool by_physics = false;
  for (const PlanStep& st : r.steps) by_physics |= st.why.find("by physics") != std::string::npos;
  EXPECT_TRUE(by_physics);
  const Scenario down =
      LoadScenario(std::string(LAMA_SOURCE_DIR) + "/tests/data/assembly/piston_upside_down.yaml");
  PlanOptions o2;
  o2.settle = BulletSettle(down.scene);
  const PlanResult r2 = PlanAssembly(down, ops, o2);
  EXPECT_FALSE(r2.feasible);
  EXPECT_NE(r2.reason.find("Fig 6.2"), std::string::npos) << r2.reason;
}

}  // namespace
}  // namespace lama::assembly
