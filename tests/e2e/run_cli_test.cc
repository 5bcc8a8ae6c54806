// lama run end to end (issue #9): result.json, validation against predictions, faults, frames.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/e2e/cli_runner.h"

namespace lama::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* kScenario = "scenarios/rod_on_pin.yaml";
const char* kProgram = "tests/data/run/land.llama";
const char* kPredictions = "tests/data/run/land_predictions.json";

std::string OutDir(const std::string& name) {
  const fs::path dir = fs::path(LAMA_BINARY_DIR) / "tmp" / "run_cli_test" / name;
  fs::remove_all(dir);
  return dir.string();
}

std::string TempFile(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(LAMA_BINARY_DIR) / "tmp" / "run_cli_test";
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

// The rod-on-pin scenario without its goal (the landing alone cannot meet it).
std::string GoallessScenario() {
  return TempFile("no_goal.yaml", "lama: scenario\nname: no-goal\nscene: " +
                                      SourcePath("scenes/rod_over_pin.yaml") +
                                      "\nrobot: " + SourcePath("robots/little_robot.yaml") +
                                      "\ndescription: '(INSERT OBJ1: [PISTON-PIN] OBJ2: [ROD "
                                      "SMALL-END-HOLE])'\n");
}

TEST(RunCliTest, WritesEveryResultFileAndMatchesThePredictedLanding) {
  const std::string out = OutDir("land");
  CliResult r = RunLama({"run", GoallessScenario(), "--program", kProgram, "--predictions",
                         kPredictions, "--out", out, "--seed", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* f : {"program.llama", "predictions.json", "trace.jsonl", "result.json"}) {
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  }
  const json j = ReadJson(out + "/result.json");
  for (const char* key : {"success", "goal_met", "seed", "error", "contacts", "sim_time_s",
                          "wall_time_s", "motions"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j.at("success"), true);
  EXPECT_TRUE(j.at("goal_met").is_null());
  EXPECT_EQ(j.at("seed"), 3);
  EXPECT_TRUE(j.at("error").is_null());
  EXPECT_EQ(j.at("contacts").at("predicted"), 1);
  EXPECT_EQ(j.at("contacts").at("matched"), 1);
  EXPECT_EQ(j.at("contacts").at("missed"), 0);
  ASSERT_EQ(j.at("motions").size(), 3u);
  const json& land = j.at("motions")[2];
  EXPECT_EQ(land.at("line"), 8);
  EXPECT_EQ(land.at("observed").at("termination"), "FORCE");
  EXPECT_EQ(land.at("predicted").at("step"), "LAND");
  EXPECT_GT(j.at("sim_time_s").get<double>(), 0.1);
  // The table on the terminal names the motions.
  EXPECT_NE(r.out.find("8:1"), std::string::npos);
}

TEST(RunCliTest, TheGoalDecidesTheExitCode) {
  const std::string out = OutDir("goal");
  CliResult r = RunLama({"run", kScenario, "--program", kProgram, "--predictions", kPredictions,
                         "--out", out, "--json"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("goal_met"), false);  // landed on the tip, not on the pin
  EXPECT_EQ(j.at("success"), false);
  EXPECT_EQ(j.at("validation_passed"), true);
}

TEST(RunCliTest, AMissedDesiredContactFailsValidation) {
  std::ifstream in(SourcePath(kPredictions));
  json p = json::parse(in);
  // Predict the landing much further on: the contact happens outside the range.
  p["motions"][2]["contacts"][0]["min"] = 2.0;
  p["motions"][2]["contacts"][0]["max"] = 2.1;
  const std::string predictions = TempFile("far.json", p.dump());
  const std::string out = OutDir("missed");
  CliResult r = RunLama({"run", GoallessScenario(), "--program", kProgram, "--predictions",
                         predictions, "--out", out, "--json"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("validation_passed"), false);
  EXPECT_EQ(j.at("contacts").at("missed"), 1);
  EXPECT_EQ(j.at("contacts").at("unexpected"), 1);
}

TEST(RunCliTest, ARaisedErrorIsLocatedInResultJson) {
  // A fault the program's check catches: the pin missing from the vise, so the landing finds
  // nothing.
  const std::string out = OutDir("missing");
  CliResult r = RunLama({"run", kScenario, "--program", kProgram, "--out", out, "--inject",
                         "missing:PISTON-PIN", "--json"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const json j = ReadJson(out + "/result.json");
  ASSERT_FALSE(j.at("error").is_null());
  EXPECT_EQ(j.at("error").at("message"), "no landing");
  EXPECT_EQ(j.at("error").at("line"), 9);
  EXPECT_EQ(j.at("faults")[0], "missing:PISTON-PIN");
}

TEST(RunCliTest, SameSeedSameTrace) {
  auto trace = [&](const std::string& name, const std::string& seed) {
    const std::string out = OutDir(name);
    RunLama({"run", GoallessScenario(), "--program", kProgram, "--out", out, "--seed", seed});
    std::ifstream in(out + "/trace.jsonl");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::string a = trace("seed_a", "5");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, trace("seed_b", "5"));
  EXPECT_NE(a, trace("seed_c", "6"));
}

TEST(RunCliTest, FramesAtTheRequestedRate) {
  const std::string out = OutDir("frames");
  CliResult r = RunLama({"run", GoallessScenario(), "--program", kProgram, "--out", out, "--frames",
                         "--fps", "10", "--size", "160x120", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(out + "/frames")) {
    if (e.path().extension() == ".png") ++pngs;
  }
  EXPECT_EQ(pngs, j.at("frames").get<int>());
  // One frame per tenth of a simulated second, and one more for the end.
  const double t = j.at("sim_time_s").get<double>();
  EXPECT_GE(pngs, static_cast<int>(t * 10));
  EXPECT_LE(pngs, static_cast<int>(t * 10) + 2);
}

TEST(RunCliTest, BadInputExitsTwoWithItsPlace) {
  const std::string out = OutDir("bad");
  struct Case {
    std::vector<std::string> extra;
    std::string message;
  };
  const std::string bad_json = TempFile("bad.json", "{\"program\": \"x\",\n \"motions\": [}\n");
  const std::string bad_axis =
      TempFile("axis.json",
               R"({"program": "x", "motions": [{"line": 1, "col": 1, "expected": [], "contacts": [)"
               R"({"a": "A", "b": "B", "axis": "Q", "min": 0, "max": 1}]}]})");
  // Predictions of another program: their lines hold no motion of this one.
  const std::string other_lines = TempFile(
      "other.json",
      R"({"program": "x", "motions": [{"line": 3, "col": 1, "expected": [], "contacts": []}]})");
  const std::string beyond = TempFile(
      "beyond.json",
      R"({"program": "x", "motions": [{"line": 999, "col": 1, "expected": [], "contacts": []}]})");
  // A contact naming no object of the world (a part by a misspelt name) could only be missed.
  const std::string no_object =
      TempFile("object.json",
               R"({"program": "x", "motions": [{"line": 4, "col": 1, "expected": [], "contacts": [)"
               R"({"a": "NOPART/X/Y", "b": "TABLE/TOP", "axis": "X", "min": 0,)"
               R"( "max": 1}]}]})");
  const std::vector<Case> cases = {
      {{"--predictions", other_lines}, "motion 1: line 3 of "},
      {{"--predictions", beyond}, "motion 1: line 999 is beyond "},
      {{"--predictions", no_object}, "contact feature 'NOPART/X/Y' names no object of the world"},
      {{"--inject", "offset:PISTON-PIN=1,2"}, "three offsets"},
      {{"--inject", "shake:3"}, "unknown fault 'shake'"},
      // An offset that sinks a part into the table, or under or off it, is no world to run in.
      {{"--inject", "offset:PISTON=0,0,-0.05"},
       "--inject: error: offset:PISTON: the offset puts PISTON 0.05 in into TABLE"},
      {{"--inject", "offset:PISTON=0,0,-5"}, "below the top of the table (12 x 12 in"},
      {{"--inject", "offset:PISTON=20,0,0"}, ", off the table (12 x 12 in"},
      {{"--inject", "grip:-1"}, "factor >= 0"},
      {{"--inject", "offset:NO-SUCH=0,0,1"},
       "--inject: error: offset:NO-SUCH: no such part (the scene has PISTON-ROD"},
      {{"--predictions", bad_json}, "bad.json:2:"},
      {{"--predictions", bad_axis}, "unknown axis 'Q'"},
      {{"--frames", "--size", "100"}, "WIDTHxHEIGHT"},
      // Frame options without frames to make would be ignored.
      {{"--camera", "overview"}, "--camera: makes frames: give --frames or --video too"},
      {{"--size", "320x240"}, "--size: makes frames"},
      {{"--fps", "10"}, "--fps: makes frames"},
      // Numeric options are checked before anything runs: a rate of 1e9 frames per second
      // would write frames until the disk fills, a NaN tolerance would match everything.
      {{"--frames", "--fps", "0"}, "--fps: expected a finite number in (0, 240], got 0"},
      {{"--frames", "--fps", "1e9"}, "--fps: expected a finite number in (0, 240]"},
      {{"--tolerance", "nan"}, "--tolerance: expected a finite number in [0, 1], got nan"},
      {{"--tolerance", "-1"}, "--tolerance: expected a finite number in [0, 1]"},
      {{"--seed", "-1"}, "--seed: expected a whole number in [0, 18446744073709551615]"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"run", kScenario, "--program", kProgram, "--out", out};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    CliResult r = RunLama(args);
    EXPECT_EQ(r.exit_code, 2) << c.message << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(fs::path(out) / "result.json"));
  // --out naming a file: refused, naming the option; the file is left as it was.
  const std::string file = TempFile("not_a_dir", "keep\n");
  CliResult r = RunLama({"run", kScenario, "--program", kProgram, "--out", file});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out: error: '" + file + "' exists and is not a directory"),
            std::string::npos)
      << r.err;
  std::ifstream in(file);
  std::string kept;
  std::getline(in, kept);
  EXPECT_EQ(kept, "keep");
}

TEST(RunCliTest, WithoutAProgramThePlanIsCompiledAndItsPredictionsChecked) {
  const std::string out = OutDir("compiled");
  CliResult r = RunLama({"run", kScenario, "--out", out, "--json", "--seed", "1"});
  // The generated program puts the rod on the pin and the physics bears the predictions out:
  // every desired contact observed where it was predicted (19 of 20 seeds, docs/run.md).
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* f :
       {"plan.sexp", "program.llama", "predictions.json", "trace.jsonl", "result.json"}) {
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  }
  // The scenario has only a description: the Assembly Planner's plan.
  std::ifstream plan_in(out + "/plan.sexp");
  std::stringstream plan;
  plan << plan_in.rdbuf();
  EXPECT_NE(plan.str().find("(INSERT OBJ1: [PISTON-PIN]"), std::string::npos) << plan.str();
  EXPECT_NE(plan.str().find("(UNGRASP OBJ: [ROD])"), std::string::npos) << plan.str();
  const json j = ReadJson(out + "/result.json");
  EXPECT_GT(j.at("contacts").at("predicted").get<int>(), 0);
  // Each executed motion the compiler generated carries its prediction.
  int predicted = 0;
  for (const json& m : j.at("motions")) predicted += m.at("predicted").is_null() ? 0 : 1;
  EXPECT_GT(predicted, 0);
  EXPECT_TRUE(j.at("goal_met").get<bool>());
  EXPECT_TRUE(j.at("success").get<bool>());
  EXPECT_EQ(j.at("contacts").at("missed").get<int>(), 0);
  EXPECT_GT(j.at("contacts").at("matched").get<int>(), 3);
}

// The piston plan's first half (Fig 1.8 steps 1-6) under default noise: the pin picked up and
// clamped, the piston picked up, mated on the pin, pushed 0.25 in onto it and let go, with every
// desired contact observed (seeds 1..10 all pass: docs/strategies.md; three here).
TEST(RunCliTest, ThePistonGoesOntoThePinUnderNoise) {
  for (const char* seed : {"1", "2", "5"}) {
    const std::string out = OutDir(std::string("piston_on_pin_") + seed);
    CliResult r =
        RunLama({"run", "scenarios/piston_on_pin.yaml", "--out", out, "--json", "--seed", seed});
    EXPECT_EQ(r.exit_code, 0) << "seed " << seed << "\n" << r.out << r.err;
    const json j = ReadJson(out + "/result.json");
    EXPECT_TRUE(j.at("goal_met").get<bool>()) << "seed " << seed;
    EXPECT_EQ(j.at("contacts").at("missed").get<int>(), 0) << "seed " << seed;
  }
}

// Issue #9: faults the planner does not know of, caught by the checks it generated - a located
// ERROR of the compiled program, never a crash or a hang.
TEST(RunCliTest, EveryFaultKindIsCaughtByAGeneratedCheck) {
  for (const char* fault :
       // The pin is clamped in the jaws: it can be off up or down in them, not into them.
       {"offset:PISTON-PIN=0,0,0.03", "missing:PISTON-PIN", "grip:0.05", "friction:5"}) {
    const std::string out =
        OutDir(std::string("fault_") + std::to_string(std::hash<std::string>{}(fault)));
    CliResult r = RunLama({"run", kScenario, "--out", out, "--seed", "1", "--inject", fault});
    EXPECT_EQ(r.exit_code, 1) << fault << "\n" << r.out << r.err;
    const json j = ReadJson(out + "/result.json");
    EXPECT_FALSE(j.at("success").get<bool>()) << fault;
    const json& e = j.at("error");
    ASSERT_TRUE(e.is_object()) << fault;
    // The ERROR form of a generated check: in program.llama, its message naming the strategy step.
    EXPECT_NE(e.at("file").get<std::string>().find("program.llama"), std::string::npos) << fault;
    EXPECT_GT(e.at("line").get<int>(), 0) << fault;
    EXPECT_EQ(e.at("message").get<std::string>().rfind("INSERT/DO/PEG-IN-HOLE/", 0), 0u)
        << fault << ": " << e.at("message");
  }
}

}  // namespace
}  // namespace lama::testing
