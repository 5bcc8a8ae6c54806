// The thesis's central claim (I.1, V.1) measured by the shipped study
// scenarios/studies/force_vs_position.yaml: at positional accuracy 0.005 in and 0.0005 in radial
// clearance, the position-only program rarely succeeds (at most 15 %) and the force-feedback
// program the feedback planner generates for the cell's world succeeds in at least 95 % of the
// trials (issue #10), the two intervals apart. 200 trials: about 30 s on two cores (label
// slow_montecarlo).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/e2e/cli_runner.h"

namespace lama::testing {
namespace {

TEST(ForceVsPosition, ForceFeedbackBeatsPositionOnlyAtTheThesisFit) {
  const std::string out =
      (std::filesystem::path(LAMA_BINARY_DIR) / "tmp" / "lama_mc_force_vs_position").string();
  std::filesystem::remove_all(out);
  const CliResult r = RunLama({"montecarlo", "--study", "scenarios/studies/force_vs_position.yaml",
                               "--out", out, "--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::cout << r.out;
  std::ifstream in(out + "/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  ASSERT_EQ(s["arms"].size(), 2u);
  const nlohmann::json& force = s["arms"][0];
  const nlohmann::json& position = s["arms"][1];
  ASSERT_EQ(force["name"], "force");
  // The force arm is generated (no program file: the plan compiled per world), the position arm
  // the hand-written position-only program.
  EXPECT_TRUE(force["program"].is_null()) << force.dump();
  EXPECT_TRUE(position["program"].is_string()) << position.dump();
  // The cell of the thesis's figures: accuracy 0.005, clearance 0.0005.
  const auto thesis_cell = [](const nlohmann::json& arm) {
    for (const nlohmann::json& c : arm["cells"]) {
      if (c["values"]["clearance"] == 0.0005 && c["values"]["accuracy"] == 0.005) return c;
    }
    return nlohmann::json();
  };
  const nlohmann::json f = thesis_cell(force), p = thesis_cell(position);
  ASSERT_FALSE(f.is_null());
  EXPECT_GE(f["trials"].get<int>(), 50) << f.dump();
  EXPECT_GE(f["success_rate"].get<double>(), 0.95) << f.dump();
  EXPECT_LE(p["success_rate"].get<double>(), 0.15) << p.dump();
  EXPECT_GT(f["ci95"][0].get<double>(), p["ci95"][1].get<double>());
}

}  // namespace
}  // namespace lama::testing
