// lama plan end to end: the piston plan, an impossible description (exit 3), a malformed operator
// file (exit 2 with file:line:col).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/e2e/cli_runner.h"

namespace lama::testing {
namespace {

TEST(PlanCliTest, PistonPlanAsJsonAndExplained) {
  const CliResult r = RunLama({"plan", "scenarios/piston_assembly.yaml", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["plan"].size(), 13u);
  EXPECT_EQ(j["plan"][1]["op"], "PLACE-IN-VISE");
  EXPECT_EQ(j["plan"][1]["obj"], "[PISTON-PIN]");
  EXPECT_EQ(j["plan"][11]["op"], "PUSH-INTO");
  const CliResult e = RunLama({"plan", "scenarios/piston_assembly.yaml", "--explain"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("(PLACE-IN-VISE OBJ: [PISTON-PIN])"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("nothing would be holding it"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("would hang on the fits"), std::string::npos) << e.out;
}

TEST(PlanCliTest, ImpossibleDescriptionExits3WithTheReason) {
  const CliResult r = RunLama({"plan", "tests/data/assembly/impossible.yaml"});
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("no plan exists"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the hand cannot hold [SHAFT]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the hand cannot hold [BLOCK]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the vise cannot take [SHAFT]: [SHAFT] is 1.4 in across the jaws"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the vise cannot take [BLOCK]"), std::string::npos) << r.err;
}

// lama compile and lama run plan the description as lama plan does, and say the same: no plan
// (exit 3, the planner's reason), not a complaint about the description's own steps.
TEST(PlanCliTest, CompileAndRunOfAnImpossibleDescriptionExit3WithThePlannersReason) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"compile", "tests/data/assembly/impossible.yaml", "-o",
                                 std::string(LAMA_BINARY_DIR) + "/tmp/impossible.llama"},
        std::vector<std::string>{"run", "tests/data/assembly/impossible.yaml", "--out",
                                 std::string(LAMA_BINARY_DIR) + "/tmp/impossible_run"}}) {
    const CliResult r = RunLama(args);
    EXPECT_EQ(r.exit_code, 3) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("no assembly plan exists"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("the hand cannot hold [SHAFT]"), std::string::npos) << r.err;
  }
  // The description's step compiled on its own would fail first for want of a held part, which
  // is what the planner was asked to arrange: that is not the reason to give.
  const CliResult peg = RunLama({"compile", "tests/data/assembly/peg_in_block.yaml", "-o",
                                 std::string(LAMA_BINARY_DIR) + "/tmp/peg_in_block.llama"});
  EXPECT_EQ(peg.exit_code, 3) << peg.err;
  EXPECT_NE(peg.err.find("no assembly plan exists"), std::string::npos) << peg.err;
  EXPECT_NE(peg.err.find("the hand turns only about the vertical"), std::string::npos) << peg.err;
  EXPECT_EQ(peg.err.find("the hand must hold"), std::string::npos) << peg.err;
}

TEST(PlanCliTest, MalformedOperatorFileExits2WithItsLocation) {
  const CliResult r = RunLama({"plan", "scenarios/piston_assembly.yaml", "--operators",
                               "tests/data/assembly/bad_operators.lisp"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad_operators.lisp:4:26"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lama::testing
