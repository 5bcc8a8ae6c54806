// The whole piston assembly (issues #7 and #9): Fig 1.8's plan compiled by the feedback planner and
// run in the simulator, under default noise, meets the scenario's goal on the true final poses
// (`lama exec`, and `lama run` with its validation on seeds 1..10); faults the planner does not
// know of are caught by the checks it generated. 10-15 s a seed in a release build: labelled
// feedback, e2e and slow.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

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

fs::path OutDir(const std::string& name) {
  const fs::path dir = fs::path(LAMA_BINARY_DIR) / "tmp" / "piston_assembly_test" / name;
  fs::remove_all(dir);
  return dir;
}

json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return json::parse(in);
}

// Issue #9: `lama run` on the piston scenario reaches the goal on each of seeds 1..10 under default
// noise, every desired contact observed and every unexpected one listed with its motion.
class PistonRunTest : public ::testing::TestWithParam<int> {};

TEST_P(PistonRunTest, ReachesTheGoalWithEveryDesiredContactObserved) {
  const std::string seed = std::to_string(GetParam());
  const fs::path out = OutDir("run_" + seed);
  CliResult r =
      RunLama({"run", "scenarios/piston_assembly.yaml", "--seed", seed, "--out", out.string()});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const json j = ReadJson(out / "result.json");
  EXPECT_TRUE(j.at("success").get<bool>());
  EXPECT_TRUE(j.at("goal_met").get<bool>()) << j.at("goal");
  EXPECT_TRUE(j.at("error").is_null()) << j.at("error");
  EXPECT_EQ(j.at("seed").get<int>(), GetParam());
  const json& c = j.at("contacts");
  EXPECT_EQ(c.at("missed").get<int>(), 0);
  EXPECT_GT(c.at("matched").get<int>(), 10);
  // The totals are the per-motion lists: each unexpected contact is listed where it happened.
  int matched = 0, standing = 0, unexpected = 0, missed = 0;
  for (const json& m : j.at("motions")) {
    matched += static_cast<int>(m.at("matched").size());
    standing += static_cast<int>(m.at("standing").size());
    unexpected += static_cast<int>(m.at("unexpected").size());
    missed += static_cast<int>(m.at("missed").size());
    for (const json& u : m.at("unexpected")) {
      EXPECT_FALSE(u.at("a").get<std::string>().empty());
      EXPECT_FALSE(u.at("b").get<std::string>().empty());
    }
  }
  EXPECT_EQ(matched, c.at("matched").get<int>());
  EXPECT_EQ(standing, c.at("standing").get<int>());
  EXPECT_EQ(unexpected, c.at("unexpected").get<int>());
  EXPECT_EQ(matched + standing + unexpected, c.at("observed").get<int>());
  // The pin rattling in the piston's hole, the fingers on what they hold: most of what is seen
  // stands between objects the plan has put together.
  EXPECT_GT(standing, unexpected);
  EXPECT_EQ(missed, 0);
}

// Seed 9: MATE's CONTACT meets a catch 0.022 in before the far wall (the pin's end squeezed in the
// curved mouth); the slide steps on past it under "maintain-contact" (docs/strategies.md). Before
// that it stopped there, turned the hole back off the pin, and failed the check after the push.
INSTANTIATE_TEST_SUITE_P(Seeds, PistonRunTest, ::testing::Range(1, 11));

// Issue #9: each fault kind, invisible to the planner, ends the piston run with exit 1 and a
// result.json error located at the generated check that caught it, its message naming the plan
// step and strategy step.
struct Fault {
  const char* inject;
  const char* caught_by;  // the start of the ERROR's message
};

void PrintTo(const Fault& f, std::ostream* os) { *os << f.inject; }

class PistonFaultTest : public ::testing::TestWithParam<Fault> {};

TEST_P(PistonFaultTest, IsCaughtByAGeneratedCheck) {
  const Fault f = GetParam();
  const fs::path out = OutDir("fault_" + std::to_string(std::hash<std::string>{}(f.inject)));
  CliResult r = RunLama({"run", "scenarios/piston_assembly.yaml", "--seed", "1", "--out",
                         out.string(), "--inject", f.inject});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const json j = ReadJson(out / "result.json");
  EXPECT_FALSE(j.at("success").get<bool>());
  EXPECT_EQ(j.at("faults").size(), 1u);
  const json& e = j.at("error");
  ASSERT_TRUE(e.is_object()) << j.dump(1);
  EXPECT_EQ(e.at("kind").get<std::string>(), "raised");
  const std::string message = e.at("message").get<std::string>();
  EXPECT_EQ(message.rfind(f.caught_by, 0), 0u) << message;
  // Located at the ERROR form in the generated program, which carries the same message.
  const fs::path program = e.at("file").get<std::string>();
  EXPECT_EQ(program.filename(), "program.llama");
  std::ifstream in(program);
  std::string line;
  for (int i = 0; i < e.at("line").get<int>() && std::getline(in, line);) ++i;
  EXPECT_NE(line.find("(ERROR"), std::string::npos) << line;
  EXPECT_NE(line.find(f.caught_by), std::string::npos) << line;
}

// What each fault breaks, seed 1: the piston placed 0.05 in off in y (its declared uncertainty is
// 0.02) meets the descending fingers; without the pin the fingers close on nothing; a grip a
// twentieth as strong lets the piston slip in the hand, so the last push ends outside its range;
// with five times the friction the first INSERT's push (the piston onto the clamped pin) jams at
// -0.133, short of its depth (-0.0445 within 0.007). Which check of that INSERT catches it is
// marginal: before the grasp's width was bounded by the span at the first touch (2026-12-24) its
// MATE stopped at Y -0.057, outside the range where its contact was predicted, and before the
// solver stopped on convergence (world_settings.h) the push jammed, as now.
INSTANTIATE_TEST_SUITE_P(
    Faults, PistonFaultTest,
    ::testing::Values(
        Fault{"offset:PISTON=0,0.05,0", "GRASP/PISTON/DESCEND touched something"},
        Fault{"missing:PISTON-PIN", "GRASP/PISTON-PIN: the fingers closed on nothing"},
        Fault{"grip:0.05", "PUSH-INTO/PISTON-PIN/PUSH touched outside"},
        Fault{"friction:5",
              "INSERT/DO/PEG-IN-HOLE/INSERT/PUSH-INTO/PUSH: stuck short of the depth"}),
    [](const ::testing::TestParamInfo<Fault>& param) {
      std::string name = param.param.inject;
      for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return name;
    });

}  // namespace
}  // namespace lama::testing
