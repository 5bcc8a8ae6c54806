// The second assembly (issue #8): a shaft collar slid onto a shaft in the vise. Its parts are about
// twice the piston-pin's size, so the plan, the program's numbers and the run all come from its
// own geometry: planned from its description, compiled, run on the simulated Little Robot.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/e2e/cli_runner.h"

namespace lama::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return json::parse(in);
}

fs::path OutDir(const std::string& name) {
  const fs::path dir = fs::path(LAMA_BINARY_DIR) / "tmp" / "collar_on_shaft_test" / name;
  fs::remove_all(dir);
  return dir;
}

TEST(CollarOnShaftTest, PlansCompilesAndReachesItsGoal) {
  const fs::path out = OutDir("run");
  const CliResult r =
      RunLama({"run", "scenarios/collar_on_shaft.yaml", "--seed", "1", "--out", out.string()});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const json j = ReadJson(out / "result.json");
  EXPECT_TRUE(j.at("goal_met").get<bool>());
  EXPECT_EQ(j.at("contacts").at("missed").get<int>(), 0);
  std::ifstream plan_in(out / "plan.sexp");
  const std::string plan((std::istreambuf_iterator<char>(plan_in)), {});
  EXPECT_NE(plan.find("(INSERT OBJ1: [SHAFT]"), std::string::npos) << plan;
}

// The SHIFT of DROP-INTO (V.4): the midpoint of [-(r + R cos t) - (L/2) sin t + E, -E] for a peg of
// radius r, a hole of radius R and length L tilted by t, E the lateral uncertainty (0.01 in for
// both scenes).
double ShiftOf(const std::string& scenario, const std::string& name) {
  const fs::path out = OutDir(name);
  fs::create_directories(out);
  const CliResult r = RunLama({"compile", scenario, "-o", (out / "p.llama").string(),
                               "--predictions", (out / "p.json").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const json predictions = ReadJson(out / "p.json");
  for (const json& m : predictions.at("operations").at(0).at("motions")) {
    if (m.at("label").get<std::string>().find("DROP-INTO/SHIFT") != std::string::npos)
      return m.at("end").get<double>() - m.at("start").get<double>();
  }
  ADD_FAILURE() << "no SHIFT in " << scenario;
  return 0.0;
}

TEST(CollarOnShaftTest, TheShiftFollowsEachScenesGeometry) {
  const double t = 0.1, E = 0.01;
  auto expected = [&](double r, double R, double L) {
    return 0.5 * ((-(r + R * std::cos(t)) - 0.5 * L * std::sin(t) + E) + (-E));
  };
  EXPECT_NEAR(ShiftOf("scenarios/rod_on_pin.yaml", "rod"), expected(0.0805, 0.081, 0.16), 2e-4);
  EXPECT_NEAR(ShiftOf("scenarios/collar_on_shaft.yaml", "collar"), expected(0.150, 0.151, 0.3),
              2e-4);
}

}  // namespace
}  // namespace lama::testing
