// lama grasps and lama path end to end on scenarios/fig4_20.yaml (IV.8, Fig 4.23).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/e2e/cli_runner.h"

namespace lama::testing {
namespace {

const nlohmann::json* Gset(const nlohmann::json& out, const std::string& component,
                           const std::string& kind) {
  for (const nlohmann::json& g : out["gsets"])
    if (g["component"] == component && g["kind"] == kind && g["accessible"].get<bool>()) return &g;
  return nullptr;
}

bool BlockedBy(const nlohmann::json& g, const std::string& solid_part) {
  for (const nlohmann::json& b : g["blocked_by"])
    if (b["solid"].get<std::string>().find(solid_part) != std::string::npos) return true;
  return false;
}

TEST(GraspsCli, Fig420Json) {
  const CliResult r = RunLama({"grasps", "scenarios/fig4_20.yaml", "--part", "ROD", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  for (const nlohmann::json& g : out["gsets"]) {
    if (g["kind"] == "PGSET[1]") {
      EXPECT_FALSE(g["accessible"].get<bool>());
    }
  }
  const nlohmann::json* pin_l3 = Gset(out, "PIN-END-CYL", "LGSET[3]");
  ASSERT_TRUE(pin_l3);
  EXPECT_EQ((*pin_l3)["status"], "blocked");
  EXPECT_TRUE(BlockedBy(*pin_l3, "SHAFT-END-CYL"));
  const nlohmann::json* pin_l2 = Gset(out, "PIN-END-CYL", "LGSET[2]");
  ASSERT_TRUE(pin_l2);
  EXPECT_EQ((*pin_l2)["status"], "blocked");  // computed: the bar overhangs it (docs/pickplace.md)
  EXPECT_TRUE(BlockedBy(*pin_l2, "BAR"));
  int bar = 0;
  for (const nlohmann::json& g : out["gsets"]) {
    if (g["component"] != "BAR" || !g["accessible"].get<bool>()) continue;
    ++bar;
    EXPECT_TRUE(BlockedBy(g, "SHAFT-END-CYL")) << g["side"];
  }
  EXPECT_EQ(bar, 2);
  const nlohmann::json* s2 = Gset(out, "SHAFT-END-CYL", "LGSET[2]");
  const nlohmann::json* s3 = Gset(out, "SHAFT-END-CYL", "LGSET[3]");
  ASSERT_TRUE(s2 && s3);
  EXPECT_EQ((*s2)["status"], "clear");
  EXPECT_EQ((*s3)["status"], "clear");
  EXPECT_GT(out["intersection_stats"]["queries"].get<int>(), 0);
  // The thesis's wrist rule blocks the bar entirely, and the shaft-end's LGSET[2] is chosen.
  const CliResult t = RunLama(
      {"grasps", "scenarios/fig4_20.yaml", "--part", "ROD", "--json", "--thesis-wrist-rule"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const nlohmann::json lit = nlohmann::json::parse(t.out);
  EXPECT_EQ(lit["choice"]["component"], "SHAFT-END-CYL");
  EXPECT_EQ(lit["choice"]["kind"], "LGSET[2]");
}

TEST(PathCli, Fig423) {
  const CliResult r = RunLama(
      {"path", "scenarios/fig4_20.yaml", "--part", "ROD", "--to", "2.44,0,1.444", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out["status"], "ok");
  EXPECT_GE(out["via_points_T"].size(), 4u);
  bool rise = false, piston = false;
  for (const auto& s : out["strategies"]) rise = rise || s == "rise-above";
  for (const auto& a : out["avoided"]) piston = piston || a == "PISTON";
  EXPECT_TRUE(rise);
  EXPECT_TRUE(piston);
  EXPECT_EQ(out["segments"].size() + 1, out["via_points_T"].size());
}

TEST(PathCli, BadInput) {
  const CliResult bad_to =
      RunLama({"path", "scenarios/fig4_20.yaml", "--part", "ROD", "--to", "2.44,zero,1"});
  EXPECT_EQ(bad_to.exit_code, 2);
  EXPECT_NE(bad_to.err.find("--to:1:"), std::string::npos) << bad_to.err;
  const CliResult bad_part = RunLama({"grasps", "scenarios/fig4_20.yaml", "--part", "CRANK"});
  EXPECT_EQ(bad_part.exit_code, 2);
  EXPECT_NE(bad_part.err.find("unknown part CRANK"), std::string::npos) << bad_part.err;
  const CliResult scene = RunLama({"grasps", "scenes/fig4_20.yaml", "--part", "ROD"});
  EXPECT_EQ(scene.exit_code, 2);
  // Into the vise's jaw: the hand and the rod would share volume with it at the goal.
  const CliResult blocked =
      RunLama({"path", "scenarios/fig4_20.yaml", "--part", "ROD", "--to", "1.9,0,1.2"});
  EXPECT_EQ(blocked.exit_code, 3) << blocked.out;
}

// No grasp at a destination beyond the robot's travel: the message says so, with the counts.
TEST(PathCli, ANoGraspMessageSaysWhatBlocksTheDestination) {
  const CliResult far =
      RunLama({"path", "scenarios/piston_assembly.yaml", "--part", "ROD", "--to", "20,0,1"});
  EXPECT_EQ(far.exit_code, 3) << far.err;
  EXPECT_NE(far.err.find("no grasp of PISTON-ROD is legal both where it is and at the "
                         "destination (20, 0, 1): 3 of 32 grasps are legal where it is, 0 at the "
                         "destination; there, grasps are blocked by"),
            std::string::npos)
      << far.err;
  EXPECT_NE(far.err.find("the robot's X travel"), std::string::npos) << far.err;
  const CliResult low =
      RunLama({"path", "scenarios/piston_assembly.yaml", "--part", "ROD", "--to", "0,0,-3"});
  EXPECT_EQ(low.exit_code, 3) << low.err;
  EXPECT_NE(low.err.find("TABLE"), std::string::npos) << low.err;
}

}  // namespace
}  // namespace lama::testing
