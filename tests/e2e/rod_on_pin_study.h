#pragma once
// End-to-end: issue #4's comparison of the two rod-on-pin example programs on the Bullet robot
// with default noise (scripts/rod_on_pin_study.sh): how many seeds meet the scenario's goal.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>

#include "tests/e2e/cli_runner.h"

namespace lama::testing {

// The number of seeds 1..n for which `program` (under scenarios/programs/) meets the goal of
// scenarios/rod_on_pin.yaml on the simulated robot; each run's outcome is printed.
inline int GoalMetCount(const std::string& program, int seeds) {
  int met = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const CliResult r =
        RunLama({"exec", "scenarios/programs/" + program + ".llama", "--scenario",
                 "scenarios/rod_on_pin.yaml", "--seed", std::to_string(seed), "--json"});
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << program << " seed " << seed << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const bool ok = j.at("goal_met").get<bool>();
    met += ok ? 1 : 0;
    std::printf("%s seed %d: goal_met %s %s\n", program.c_str(), seed, ok ? "true" : "false",
                j.at("error").is_null() ? "" : j.at("error").at("message").dump().c_str());
  }
  std::printf("%s: goal met in %d of %d seeds\n", program.c_str(), met, seeds);
  return met;
}

}  // namespace lama::testing
