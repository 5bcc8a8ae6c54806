// End to end: `lama exec` on shipped and temporary programs - exit codes, the JSON summary, the
// trace file, parameters and seeds.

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

std::string TempPath(const std::string& name) {
  const fs::path dir = fs::path(LAMA_BINARY_DIR) / "tmp" / "exec_cli_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string WriteProgram(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path) << text;
  return path;
}

std::vector<json> ReadTrace(const std::string& path) {
  std::ifstream in(path);
  std::vector<json> out;
  for (std::string line; std::getline(in, line);) out.push_back(json::parse(line));
  return out;
}

TEST(ExecCliTest, FinishedProgramExitsZeroWithSummaryAndTrace) {
  const std::string program = WriteProgram(
      "land.llama", "(CHANGE X BY -0.2 WHILE (XFORCE > (- \"detect-contact\")))\n(GETMF XPOS)\n");
  const std::string trace = TempPath("land.jsonl");
  fs::remove(trace);
  CliResult r = RunLama({"exec", program, "--scenario", kScenario, "--trace", trace, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("status"), "finished");
  EXPECT_TRUE(j.at("error").is_null());
  EXPECT_EQ(j.at("motions"), 1);
  EXPECT_EQ(j.at("terminations").at("FORCE"), 1);
  EXPECT_EQ(j.at("goal_met"), false);  // the kinematic robot makes no fits
  const std::vector<json> records = ReadTrace(trace);
  ASSERT_EQ(records.size(), 1u);
  const json& rec = records[0];
  EXPECT_EQ(rec.at("termination"), "FORCE");
  EXPECT_EQ(rec.at("source").at("line"), 1);
  EXPECT_EQ(rec.at("source").at("col"), 1);
  EXPECT_EQ(rec.at("request").at("goals")[0].at("axis"), "X");
  for (const char* key : {"start", "end", "forces", "time_s", "statement", "local_ref"}) {
    EXPECT_TRUE(rec.contains(key)) << key;
  }
  ASSERT_TRUE(rec.contains("ground_truth"));
  EXPECT_EQ(rec.at("ground_truth").at("contacts")[0].at("b"), "PISTON-PIN/PIN/TOP");
}

TEST(ExecCliTest, RaisedErrorExitsOneWithItsLocation) {
  const std::string program =
      WriteProgram("raise.llama", "(CHANGE Z BY 0.1)\n  (ERROR \"no contact\")\n");
  CliResult r = RunLama({"exec", program, "--scenario", kScenario, "--json"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("status"), "error");
  EXPECT_EQ(j.at("error").at("message"), "no contact");
  EXPECT_EQ(j.at("error").at("line"), 2);
  EXPECT_EQ(j.at("error").at("col"), 3);
  EXPECT_EQ(j.at("error").at("file"), program);
  EXPECT_EQ(j.at("motions"), 1);
  EXPECT_NE(r.err.find(program + ":2:3: error: ERROR raised: no contact"), std::string::npos)
      << r.err;
}

TEST(ExecCliTest, CheckErrorsExitTwoAndMoveNothing) {
  const std::string program =
      WriteProgram("bad.llama", "(CHANGE X BY 0.1)\n(CHANGE RX BY 0.1)\n(FOO)\n");
  const std::string trace = TempPath("bad.jsonl");
  fs::remove(trace);
  CliResult r = RunLama({"exec", program, "--scenario", kScenario, "--trace", trace, "--json"});
  EXPECT_EQ(r.exit_code, 2);
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("status"), "error");
  EXPECT_EQ(j.at("error").at("line"), 2);
  EXPECT_EQ(j.at("error").at("col"), 9);
  EXPECT_EQ(j.at("errors").size(), 2u);
  EXPECT_EQ(j.at("motions"), 0);
  EXPECT_FALSE(fs::exists(trace));  // nothing ran: no trace
  EXPECT_NE(r.err.find(program + ":3:2: error: unknown function FOO"), std::string::npos) << r.err;
}

TEST(ExecCliTest, RunTimeFaultExitsTwoWithItsLocation) {
  const std::string program = WriteProgram("fault.llama", "(SETQ D 3)\n(CHANGE Z BY D)\n");
  CliResult r = RunLama({"exec", program, "--scenario", kScenario});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(program + ":2:1: error: CHANGE Z BY 3 in"), std::string::npos) << r.err;
}

TEST(ExecCliTest, ParametersComeFromTheRobotFileAndTheCommandLine) {
  const std::string program =
      WriteProgram("param.llama", "(CHANGE Y BY \"y\")\n(LIST (GETMF YPOS) \"detect-contact\")\n");
  CliResult missing = RunLama({"exec", program, "--scenario", kScenario});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("unknown parameter \"y\""), std::string::npos) << missing.err;
  CliResult r = RunLama({"exec", program, "--scenario", kScenario, "--param", "y=2.54mm", "--param",
                         "detect-contact=0.7", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_DOUBLE_EQ(json::parse(r.out).at("final_axes").at("Y").get<double>(), 0.1);
  CliResult bad = RunLama({"exec", program, "--scenario", kScenario, "--param", "y=fast"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--param: error: parameter y: expected a number"), std::string::npos)
      << bad.err;
}

TEST(ExecCliTest, SameSeedSameTraceOtherSeedOtherTrace) {
  const std::string program =
      WriteProgram("seed.llama", "(CHANGE X BY -0.2 WHILE (XFORCE > -0.5))\n(CHANGE Z BY 0.1)\n");
  auto run = [&](const std::string& seed, const std::string& name) {
    const std::string trace = TempPath(name);
    CliResult r =
        RunLama({"exec", program, "--scenario", kScenario, "--seed", seed, "--trace", trace});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::ifstream in(trace);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::string a = run("11", "seed_a.jsonl");
  const std::string b = run("11", "seed_b.jsonl");
  const std::string c = run("12", "seed_c.jsonl");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);  // another hidden positioning error
}

TEST(ExecCliTest, ExamplePrograms) {
  // Both examples check; on the kinematic robot (solid boxes, no holes) neither can make the fit,
  // and each stops at its own error branch. The Bullet robot of issue #3 runs them for real.
  for (const char* p : {"scenarios/programs/rod_on_pin_force.llama",
                        "scenarios/programs/rod_on_pin_position.llama"}) {
    CliResult r = RunLama({"exec", p, "--scenario", kScenario, "--json"});
    EXPECT_EQ(r.exit_code, 1) << p << ": " << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j.at("status"), "error") << p;
    EXPECT_EQ(j.at("goal_met"), false) << p;
  }
  CliResult force = RunLama(
      {"exec", "scenarios/programs/rod_on_pin_force.llama", "--scenario", kScenario, "--json"});
  EXPECT_NE(json::parse(force.out).at("error").at("message").get<std::string>().find("no landing"),
            std::string::npos);
}

TEST(ExecCliTest, UsageErrors) {
  EXPECT_EQ(RunLama({"exec", "scenarios/programs/rod_on_pin_force.llama"}).exit_code, 2);
  EXPECT_EQ(RunLama({"exec", "no_such.llama", "--scenario", kScenario}).exit_code, 2);
  EXPECT_EQ(
      RunLama({"exec", "scenarios/programs/rod_on_pin_force.llama", "--scenario", "no_such.yaml"})
          .exit_code,
      2);
  EXPECT_EQ(RunLama({"exec", "scenarios/programs/rod_on_pin_force.llama", "--scenario", kScenario,
                     "--robot", "bullet"})
                .exit_code,
            2);
}

}  // namespace
}  // namespace lama::testing
