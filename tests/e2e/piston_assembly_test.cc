// The whole piston assembly (issue #7): Fig 1.8's plan compiled by the feedback planner and run in
// the simulator with `lama exec`, under default noise, meets the scenario's goal on the true final
// poses. About 35 s a seed in a release build: labelled feedback and slow.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/e2e/cli_runner.h"

namespace lama::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(PistonAssemblyTest, TheCompiledPlanMeetsTheGoalUnderNoise) {
  const fs::path dir = fs::path(LAMA_BINARY_DIR) / "tmp" / "piston_assembly_test";
  fs::create_directories(dir);
  const std::string program = (dir / "piston.llama").string();
  CliResult c = RunLama({"compile", "scenarios/piston_assembly.yaml", "-o", program});
  ASSERT_EQ(c.exit_code, 0) << c.out << c.err;
  for (const char* seed : {"1", "2"}) {
    CliResult r = RunLama({"exec", program, "--scenario", "scenarios/piston_assembly.yaml",
                           "--seed", seed, "--json"});
    EXPECT_EQ(r.exit_code, 0) << "seed " << seed << "\n" << r.out << r.err;
    const json j = json::parse(r.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << r.out;
    EXPECT_EQ(j.at("status").get<std::string>(), "finished") << "seed " << seed << "\n" << r.out;
    EXPECT_TRUE(j.at("goal_met").get<bool>()) << "seed " << seed << "\n" << r.out;
  }
}

}  // namespace
}  // namespace lama::testing
