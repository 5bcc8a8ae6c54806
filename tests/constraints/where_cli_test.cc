// `lama where` end to end on the shipped scenarios: ranges as text and JSON, located errors in
// --constraint text, exit codes.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/e2e/cli_runner.h"

namespace lama {
namespace {

using testing::RunLama;
using testing::SourcePath;

const std::string kScenario = "scenarios/piston_assembly.yaml";

TEST(WhereCli, PrintsTheRangesOfThePistonOnTheTable) {
  const auto r = RunLama({"where", kScenario, "--part", "PISTON", "--constraint",
                          "(AGAINST (PISTON BODY TOP) (TABLE TOP))"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("z = 0.275"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rows of the AT array fixed"), std::string::npos);
  EXPECT_NE(r.out.find("intersection operations"), std::string::npos);
}

TEST(WhereCli, JsonGivesBoxesOrientationAndStats) {
  const auto r = RunLama({"where", kScenario, "--part", "PIN", "--constraint",
                          "(PARTLY (FITS-IN [PIN] [PISTON PIN-HOLE]) 0.25)", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["part"], "PISTON-PIN");
  ASSERT_EQ(j["ranges"].size(), 2u);
  const nlohmann::json& range = j["ranges"][0];
  EXPECT_EQ(range["base"]["name"], "PISTON PIN-HOLE");
  EXPECT_EQ(range["orientation"]["kind"], "axis");
  const double hi_z = range["positions_all"][0]["hi"][2];
  EXPECT_NEAR(hi_z, (0.55 + 0.589) / 2 - 0.25, 1e-9);
  EXPECT_GT(j["intersection_stats"]["queries"].get<int>(), 0);
  EXPECT_TRUE(range.contains("example_pose_T"));
}

TEST(WhereCli, SeveralConstraintsMustAllHold) {
  const auto r = RunLama({"where", kScenario, "--part", "ROD", "--constraint",
                          "(AGAINST (ROD PIN-END-CYL SIDE) (TABLE TOP))", "--constraint",
                          "(FACING+ (ROD BAR TOP) UP)", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["ranges"][0]["orientation"]["fixed_rows_B"]["z"][2], 1.0);
}

TEST(WhereCli, ErrorsInConstraintTextAreLocatedAndExit2) {
  const auto r = RunLama({"where", kScenario, "--part", "PISTON", "--constraint",
                          "(AGAINST (PISTON BODY TOP) (TABLE TOP))", "--constraint",
                          "(AGAINST (PISTON BODY TOPP) (TABLE TOP))"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--constraint[2]:1:23: error: unknown feature TOPP"), std::string::npos)
      << r.err;
  const auto unclosed =
      RunLama({"where", kScenario, "--part", "PISTON", "--constraint", "(AGAINST (PISTON TOP)"});
  EXPECT_EQ(unclosed.exit_code, 2);
  EXPECT_NE(unclosed.err.find("--constraint[1]:1:"), std::string::npos) << unclosed.err;
  const auto part = RunLama(
      {"where", kScenario, "--part", "CRANKSHAFT", "--constraint", "(ABOVE [CRANKSHAFT] TABLE)"});
  EXPECT_EQ(part.exit_code, 2);
  EXPECT_NE(part.err.find("unknown part CRANKSHAFT"), std::string::npos) << part.err;
  const auto missing = RunLama({"where", kScenario, "--part", "PISTON"});
  EXPECT_EQ(missing.exit_code, 2);
}

TEST(WhereCli, NoPlaceIsExit3AndUnsupportedIsExit1) {
  const auto none = RunLama({"where", kScenario, "--part", "PIN", "--constraint",
                             "(PARTLY (FITS-IN [PIN] [PISTON PIN-HOLE]) 0.9)"});
  EXPECT_EQ(none.exit_code, 3) << none.out;
  EXPECT_NE(none.out.find("empty"), std::string::npos);
  const auto roll = RunLama({"where", kScenario, "--part", "PISTON", "--constraint",
                             "(AGAINST (PISTON BODY TOP) (PIN SIDE))"});
  EXPECT_EQ(roll.exit_code, 1);
  EXPECT_NE(roll.out.find("unsupported"), std::string::npos);
}

TEST(WhereCli, HelpDescribesTheConstraintSyntax) {
  const auto r = RunLama({"where", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"--constraint", "AGAINST", "FITS-IN", "PARTLY", "ALMOST",
                        "([PART] FEATURE)", "docs/spatial.md"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  }
}

}  // namespace
}  // namespace lama
