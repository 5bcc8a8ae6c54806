// The golden table of LLAMA programs (issue #4): every tests/llama/golden/NAME.llama is checked
// and run on the kinematic robot, and what happens - the outcome line, then one trace record per
// motion - must match NAME.expected. Numbers are compared to 1e-7.
//
// A program's leading ";;" comment lines set up its run:
//   ;; golden: what it shows
//   ;;   (lines indented after ";;" continue the description)
//   ;; scenario: scenarios/rod_on_pin.yaml          (the default)
//   ;; world: scene | empty                         (scene: boxes from the scene; the default)
//   ;; obstacle: A B xmin ymin zmin rzmin xmax ymax zmax rzmax [stiffness [torsional]]
//   ;; param: NAME=VALUE
//   ;; seed: N                                      (default 1)
//   ;; positioning-error: on | off                  (default off: readings are exact)
//
// Regenerate the expected files after a deliberate change with LAMA_UPDATE_GOLDEN=1, and review
// the difference.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/common/error.h"
#include "engine/common/text.h"
#include "engine/model/loader.h"
#include "llama_runtime/checker.h"
#include "llama_runtime/interpreter.h"
#include "llama_runtime/trace.h"
#include "robots/kinematic_robot.h"

namespace lama::llama {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* kGoldenDir = "tests/llama/golden";

std::vector<std::string> GoldenPrograms() {
  std::vector<std::string> names;
  const fs::path dir = fs::path(LAMA_SOURCE_DIR) / kGoldenDir;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".llama") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Setup {
  std::string scenario = "scenarios/rod_on_pin.yaml";
  bool scene_world = true;
  std::vector<KinematicObstacle> obstacles;
  std::vector<std::string> params;
  std::uint64_t seed = 1;
  bool positioning_error = false;
};

double ParseNumber(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') throw std::runtime_error("bad number in directive: " + s);
  return v;
}

Setup ParseSetup(const std::string& text) {
  Setup s;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(";;", 0) != 0) break;
    if (line.rfind(";;  ", 0) == 0) continue;  // an indented continuation of the description
    const std::string body = Trim(line.substr(2));
    const std::size_t colon = body.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = Trim(body.substr(0, colon));
    const std::string value = Trim(body.substr(colon + 1));
    if (key == "scenario") {
      s.scenario = value;
    } else if (key == "world") {
      if (value != "scene" && value != "empty") throw std::runtime_error("world: " + value);
      s.scene_world = value == "scene";
    } else if (key == "param") {
      s.params.push_back(value);
    } else if (key == "seed") {
      s.seed = static_cast<std::uint64_t>(ParseNumber(value));
    } else if (key == "positioning-error") {
      s.positioning_error = value == "on";
    } else if (key == "obstacle") {
      std::istringstream words(value);
      std::vector<std::string> w;
      for (std::string x; words >> x;) w.push_back(x);
      if (w.size() < 10) throw std::runtime_error("obstacle: needs A B and 8 limits: " + value);
      KinematicObstacle o;
      o.a = w[0];
      o.b = w[1];
      for (std::size_t d = 0; d < 4; ++d) {
        o.min[d] = ParseNumber(w[2 + d]);
        o.max[d] = ParseNumber(w[6 + d]);
      }
      if (w.size() > 10) o.stiffness = ParseNumber(w[10]);
      if (w.size() > 11) o.torsional_stiffness = ParseNumber(w[11]);
      s.obstacles.push_back(o);
    } else if (key != "golden") {
      throw std::runtime_error("unknown golden directive: " + key);
    }
  }
  return s;
}

const Scenario& CachedScenario(const std::string& path) {
  static std::map<std::string, Scenario> cache;
  auto it = cache.find(path);
  if (it == cache.end()) {
    it = cache.emplace(path, LoadScenario((fs::path(LAMA_SOURCE_DIR) / path).string())).first;
  }
  return it->second;
}

std::string At(const SourceLocation& l) {
  return std::to_string(l.line) + ":" + std::to_string(l.col);
}

// What happened, as the lines of the expected file.
std::vector<json> RunGolden(const std::string& name) {
  const std::string rel = std::string(kGoldenDir) + "/" + name + ".llama";
  const std::string text = ReadText(fs::path(LAMA_SOURCE_DIR) / rel);
  const Setup setup = ParseSetup(text);
  const Scenario& scenario = CachedScenario(setup.scenario);
  ParameterTable params = ParameterTable::FromRobot(scenario.robot);
  for (const std::string& p : setup.params) params.SetFromAssignment(p, SourceLocation{"param"});

  std::vector<json> lines;
  CheckResult checked = ReadAndCheck(text, rel, scenario.robot, params);
  if (!checked.ok()) {
    json errors = json::array();
    for (const Diagnostic& d : checked.errors) errors.push_back(At(d.where) + ": " + d.message);
    lines.push_back({{"outcome", "check"}, {"errors", errors}});
    return lines;
  }
  KinematicOptions options;
  options.seed = setup.seed;
  options.positioning_error = setup.positioning_error;
  std::unique_ptr<KinematicRobot> robot;
  if (setup.scene_world) {
    robot = MakeKinematicRobot(scenario, options);
  } else {
    // The scene's start, no obstacles but the directive's.
    AxisValues start = MakeKinematicRobot(scenario, KinematicOptions{})->ReadAxes();
    robot = std::make_unique<KinematicRobot>(scenario.robot, start,
                                             std::vector<KinematicObstacle>{}, options);
  }
  for (const KinematicObstacle& o : setup.obstacles) robot->AddObstacle(o);
  JsonLinesTrace trace(scenario.robot);
  const RunResult r = RunProgram(*checked.program, *robot, params, &trace);
  json outcome = {{"outcome", ToString(r.status)}, {"motions", r.motions}};
  if (r.status == RunResult::Status::kFinished) {
    outcome["value"] = r.value.ToString();
  } else {
    outcome["at"] = At(r.where);
    outcome["message"] = r.message;
  }
  lines.push_back(outcome);
  std::istringstream records(trace.text());
  for (std::string line; std::getline(records, line);) lines.push_back(json::parse(line));
  return lines;
}

// Compares JSON values, numbers to 1e-7; returns the first difference ("" when equal).
std::string Diff(const json& want, const json& got, const std::string& path) {
  if (want.is_number() && got.is_number()) {
    const double a = want.get<double>();
    const double b = got.get<double>();
    if (std::abs(a - b) <= 1e-7 * std::max(1.0, std::abs(a))) return "";
    return path + ": expected " + want.dump() + ", got " + got.dump();
  }
  if (want.type() != got.type()) return path + ": expected " + want.dump() + ", got " + got.dump();
  if (want.is_object()) {
    for (auto it = want.begin(); it != want.end(); ++it) {
      if (!got.contains(it.key())) return path + "." + it.key() + ": missing";
      std::string d = Diff(it.value(), got.at(it.key()), path + "." + it.key());
      if (!d.empty()) return d;
    }
    for (auto it = got.begin(); it != got.end(); ++it) {
      if (!want.contains(it.key())) return path + "." + it.key() + ": unexpected";
    }
    return "";
  }
  if (want.is_array()) {
    if (want.size() != got.size()) {
      return path + ": expected " + std::to_string(want.size()) + " items, got " +
             std::to_string(got.size()) + ": " + got.dump();
    }
    for (std::size_t i = 0; i < want.size(); ++i) {
      std::string d = Diff(want[i], got[i], path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  return want == got ? "" : path + ": expected " + want.dump() + ", got " + got.dump();
}

class GoldenTest : public ::testing::TestWithParam<std::string> {};

TEST_P(GoldenTest, MatchesExpected) {
  const std::string name = GetParam();
  const std::vector<json> got = RunGolden(name);
  const fs::path expected_path = fs::path(LAMA_SOURCE_DIR) / kGoldenDir / (name + ".expected");
  if (const char* update = std::getenv("LAMA_UPDATE_GOLDEN");
      update && std::string(update) == "1") {
    std::ofstream out(expected_path, std::ios::binary);
    for (const json& j : got) out << j.dump() << "\n";
    GTEST_SKIP() << "rewrote " << expected_path;
  }
  ASSERT_TRUE(fs::exists(expected_path)) << expected_path << " is missing (LAMA_UPDATE_GOLDEN=1)";
  std::istringstream in(ReadText(expected_path));
  std::vector<json> want;
  for (std::string line; std::getline(in, line);) {
    if (!Trim(line).empty()) want.push_back(json::parse(line));
  }
  ASSERT_EQ(want.size(), got.size())
      << "lines: first expected " << want.front().dump() << "\nfirst got " << got.front().dump();
  for (std::size_t i = 0; i < want.size(); ++i) {
    const std::string d = Diff(want[i], got[i], "line " + std::to_string(i + 1));
    EXPECT_TRUE(d.empty()) << name << ": " << d;
  }
}

INSTANTIATE_TEST_SUITE_P(Llama, GoldenTest, ::testing::ValuesIn(GoldenPrograms()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string n = param_info.param;
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

TEST(GoldenTableTest, HasAtLeastFortyPrograms) { EXPECT_GE(GoldenPrograms().size(), 40u); }

}  // namespace
}  // namespace lama::llama
