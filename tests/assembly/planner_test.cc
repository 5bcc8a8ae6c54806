// The Assembly Planner (thesis ch. VI): Fig 1.7 to Fig 1.8, and decisions that follow the
// geometry rather than a stored answer.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "engine/model/loader.h"
#include "llama_runtime/reader/sexpr.h"
#include "planner/assembly/planner.h"

namespace lama::assembly {
namespace {

std::string Source(const std::string& rel) { return std::string(LAMA_SOURCE_DIR) + "/" + rel; }

const OperatorLibrary& Ops() {
  static const OperatorLibrary ops =
      LoadOperators(Source("scenarios/operators/assembly_operators.lisp"));
  return ops;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The parts a step's OBJ, OBJ1 and OBJ2 name (components ignored), with its operator.
std::string Signature(const AssemblyStep& st, const SceneModel& scene) {
  std::string s = st.op;
  for (const char* key : {"OBJ", "OBJ1", "OBJ2"}) {
    const sexpr::Node* n = st.Arg(key);
    if (n == nullptr) continue;
    s += std::string(" ") + key + ":";
    const auto add = [&](const sexpr::Node& ref) {
      s += " " + scene.part(scene.FindPart(ref[0].text)).name;
    };
    if (n->bracket) {
      add(*n);
    } else {
      for (std::size_t i = 1; i < n->size(); ++i) add((*n)[i]);
    }
  }
  return s;
}

TEST(AssemblyPlannerTest, PistonDescriptionGivesFig18) {
  const Scenario sc = LoadScenario(Source("scenarios/piston_assembly.yaml"));
  const PlanResult r = PlanAssembly(sc, Ops());
  ASSERT_TRUE(r.feasible) << r.reason;
  const std::string text = FormatPlan(r);
  // Golden: the checked-in plan, byte for byte.
  EXPECT_EQ(text, ReadText(Source("tests/assembly/golden/piston_plan.lisp"))) << text;
  // Fig 1.8, as the scenario carries it: the same operations on the same parts, in order.
  const std::vector<AssemblyStep> ours =
      ParseAssemblySteps(sexpr::ReadAll(text, "planned"), sc.scene);
  ASSERT_TRUE(sc.plan.has_value());
  ASSERT_EQ(ours.size(), sc.plan->size()) << text;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    EXPECT_EQ(Signature(ours[i], sc.scene), Signature((*sc.plan)[i], sc.scene)) << "step " << i + 1;
  }
  // The search had to back out of putting the piston in the vise (VI.2).
  bool backtracked = false;
  for (const std::string& t : r.tried)
    backtracked |= t.find("backtrack from step 1") != std::string::npos;
  EXPECT_TRUE(backtracked);
  EXPECT_DOUBLE_EQ(r.vise_angle, 0.0);
}

// Planning for the feedback planner (lama compile, lama run): the vise takes only what its
// PLACE-IN-VISE clamps, a part's longest solid cylinder lying horizontal. The standing piston is
// refused at once, not after the failed second step, and the plan is Fig 1.8 still.
TEST(AssemblyPlannerTest, PlanningForTheCompilerClampsRoundStockOnly) {
  const Scenario sc = LoadScenario(Source("scenarios/piston_assembly.yaml"));
  PlanOptions options;
  options.clamps_as_compiled = true;
  const PlanResult r = PlanAssembly(sc, Ops(), options);
  ASSERT_TRUE(r.feasible) << r.reason;
  EXPECT_EQ(FormatPlan(r), ReadText(Source("tests/assembly/golden/piston_plan.lisp")));
  bool refused = false, backtracked = false;
  for (const std::string& t : r.tried) {
    refused |= t.find("[PISTON] BODY stands 90 deg from the horizontal") != std::string::npos;
    backtracked |= t.find("backtrack from step 1") != std::string::npos;
  }
  EXPECT_TRUE(refused);
  EXPECT_FALSE(backtracked);
}

TEST(AssemblyPlannerTest, JsonHasTheSteps) {
  const Scenario sc = LoadScenario(Source("scenarios/piston_assembly.yaml"));
  const nlohmann::json j = PlanJson(PlanAssembly(sc, Ops()));
  ASSERT_EQ(j["plan"].size(), 13u);
  EXPECT_EQ(j["plan"][0]["op"], "GRASP");
  EXPECT_EQ(j["plan"][0]["obj"], "[PISTON-PIN]");
  EXPECT_EQ(j["plan"][4]["obj1"], "[PISTON-PIN]");
  EXPECT_EQ(j["plan"][4]["obj2"], "[PISTON PIN-HOLE]");
  EXPECT_EQ(j["plan"][3]["such_that"], "(FACING+ ([PISTON] TOP) DOWN)");
  EXPECT_TRUE(j["plan"][0]["such_that"].is_null());
}

// The hand holds the heavier part for the final push so that less hangs on the fits: make the
// rod the heavy one and the choice flips.
TEST(AssemblyPlannerTest, MassesDecideWhoIsHeldForThePush) {
  Scenario sc = LoadScenario(Source("scenarios/piston_assembly.yaml"));
  sc.scene.parts[static_cast<std::size_t>(sc.scene.FindPart("PISTON-ROD"))].material = "steel";
  sc.scene.parts[static_cast<std::size_t>(sc.scene.FindPart("PISTON"))].material = "aluminium";
  const PlanResult r = PlanAssembly(sc, Ops());
  ASSERT_TRUE(r.feasible) << r.reason;
  std::string removed;
  for (const PlanStep& st : r.steps)
    if (st.op == "REMOVE-FROM-VISE") removed = st.args.front().second;
  EXPECT_EQ(removed, "[ROD]") << FormatPlan(r);
}

TEST(AssemblyPlannerTest, AViseTooNarrowForThePinMakesItInfeasible) {
  Scenario sc = LoadScenario(Source("scenarios/piston_assembly.yaml"));
  sc.robot.axis(Axis::kVG).max = 0.15;  // the pin is 0.161 in across
  const PlanResult r = PlanAssembly(sc, Ops());
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("the vise opens only to 0.15 in"), std::string::npos) << r.reason;
}

TEST(AssemblyPlannerTest, AHandTooNarrowForThePistonMakesItInfeasible) {
  Scenario sc = LoadScenario(Source("scenarios/piston_assembly.yaml"));
  sc.robot.hand.max_opening = 0.5;  // the piston is 0.589 in across
  const PlanResult r = PlanAssembly(sc, Ops());
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("the hand cannot hold [PISTON]"), std::string::npos) << r.reason;
}

// A pin as long as the jaws are deep does not stick out: the pin cannot be the clamped part.
TEST(AssemblyPlannerTest, APinTooShortForTheJawsCannotBeClamped) {
  Scenario sc = LoadScenario(Source("scenarios/piston_assembly.yaml"));
  sc.scene.vise->jaw_size.x() = 0.6;
  const PlanResult r = PlanAssembly(sc, Ops());
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("sticks out"), std::string::npos) << r.reason;
}

TEST(AssemblyPlannerTest, APistonStandingCavityDownIsRefused) {
  const Scenario sc = LoadScenario(Source("tests/data/assembly/piston_upside_down.yaml"));
  const PlanResult r = PlanAssembly(sc, Ops());
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("Fig 6.2"), std::string::npos) << r.reason;
}

// The rod-on-pin scene starts with the pin clamped and the rod in the hand: nothing to set up.
TEST(AssemblyPlannerTest, PartsAlreadyClampedAndHeldNeedNoSetup) {
  const Scenario sc = LoadScenario(Source("scenarios/rod_on_pin.yaml"));
  const PlanResult r = PlanAssembly(sc, Ops());
  ASSERT_TRUE(r.feasible) << r.reason;
  EXPECT_EQ(FormatPlan(r),
            "(INSERT OBJ1: [PISTON-PIN]\n        OBJ2: [ROD SMALL-END-HOLE])\n"
            "(UNGRASP OBJ: [ROD])\n");
}

TEST(AssemblyPlannerTest, TheSearchIsBounded) {
  const Scenario sc = LoadScenario(Source("scenarios/piston_assembly.yaml"));
  PlanOptions o;
  o.max_nodes = 3;
  const PlanResult r = PlanAssembly(sc, Ops(), o);
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("search bound of 3"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace lama::assembly
