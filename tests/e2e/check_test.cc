// End-to-end: `lama check` on the shipped files and on every file of tests/data/bad.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/geometry/rigid_transform.h"
#include "tests/e2e/cli_runner.h"

namespace lama::testing {
namespace {

using nlohmann::json;

TEST(CheckCliTest, PistonScenarioIsValid) {
  CliResult r = RunLama({"check", "scenarios/piston_assembly.yaml"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("part PISTON-ROD"), std::string::npos);
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(CheckCliTest, ShippedScenesAndRobotsAreValid) {
  for (const char* f :
       {"scenes/enya15_parts.yaml", "scenes/little_robot_cell.yaml", "scenes/piston_start.yaml",
        "scenes/rod_over_pin.yaml", "robots/little_robot.yaml", "scenarios/rod_on_pin.yaml"}) {
    CliResult r = RunLama({"check", f});
    EXPECT_EQ(r.exit_code, 0) << f << ": " << r.err;
  }
}

const json* FindNamed(const json& array, const std::string& name) {
  for (const json& item : array) {
    if (item.at("name") == name) return &item;
  }
  return nullptr;
}

TEST(CheckCliTest, JsonListsTheRodWithTheThesisDimensions) {
  CliResult r = RunLama({"check", "scenarios/piston_assembly.yaml", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  const json* rod = FindNamed(j.at("parts"), "PISTON-ROD");
  ASSERT_NE(rod, nullptr);
  const json& comps = rod->at("components");
  ASSERT_EQ(comps.size(), 5u);
  struct Expected {
    const char* name;
    const char* type;
    std::vector<double> dims;  // size, or radius + length
    double z;
  };
  const Expected expected[] = {{"BAR", "cuboid", {0.2, 0.2, 0.62}, 0.0},
                               {"SHAFT-END-CYL", "cylinder", {0.156, 0.114}, 0.466},
                               {"SHAFT-END-HOLE", "cylinder-hole", {0.089, 0.114}, 0.466},
                               {"PIN-END-CYL", "cylinder", {0.134, 0.16}, -0.444},
                               {"PIN-END-HOLE", "cylinder-hole", {0.081, 0.16}, -0.444}};
  for (const Expected& e : expected) {
    const json* c = FindNamed(comps, e.name);
    ASSERT_NE(c, nullptr) << e.name;
    EXPECT_EQ(c->at("type"), e.type);
    if (e.dims.size() == 3) {
      for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(c->at("size")[i].get<double>(), e.dims[i]);
    } else {
      EXPECT_DOUBLE_EQ(c->at("radius").get<double>(), e.dims[0]);
      EXPECT_DOUBLE_EQ(c->at("length").get<double>(), e.dims[1]);
    }
    EXPECT_NEAR(c->at("position")[2].get<double>(), e.z, 1e-12) << e.name;
    ASSERT_EQ(c->at("rotation").size(), 3u);
  }
  // The link angles (0, pi/2, 0): each cylinder's axis (third column) along the bar's x.
  const json& R = FindNamed(comps, "SHAFT-END-CYL")->at("rotation");
  EXPECT_NEAR(R[0][2].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(R[2][2].get<double>(), 0.0, 1e-12);
}

TEST(CheckCliTest, CylinderWorldPositionsAlongTheBarAxis) {
  // Where the scene places the rod (upright in its stand), the two cylinders sit 0.466 and
  // -0.444 along the bar's axis from the bar's center, in world (table) coordinates.
  CliResult r = RunLama({"check", "scenarios/piston_assembly.yaml", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  const json* placement = nullptr;
  for (const json& p : j.at("placements")) {
    if (p.at("part") == "PISTON-ROD") placement = &p;
  }
  ASSERT_NE(placement, nullptr);
  auto vec = [](const json& a) { return Eigen::Vector3d(a[0], a[1], a[2]); };
  Eigen::Matrix3d R_TP;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) R_TP(i, k) = placement->at("rotation")[i][k].get<double>();
  }
  const RigidTransform X_TP(R_TP, vec(placement->at("position")));
  const json& comps = FindNamed(j.at("parts"), "PISTON-ROD")->at("components");
  auto world = [&](const char* name) { return X_TP * vec(FindNamed(comps, name)->at("position")); };
  const Eigen::Vector3d bar = world("BAR");
  Eigen::Matrix3d R_PB;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k)
      R_PB(i, k) = FindNamed(comps, "BAR")->at("rotation")[i][k].get<double>();
  }
  const Eigen::Vector3d bar_axis_T = R_TP * R_PB.col(2);
  EXPECT_NEAR((world("SHAFT-END-CYL") - bar).dot(bar_axis_T), 0.466, 1e-12);
  EXPECT_NEAR((world("PIN-END-CYL") - bar).dot(bar_axis_T), -0.444, 1e-12);
  // And nothing off the axis.
  EXPECT_NEAR(((world("PIN-END-CYL") - bar) - (-0.444) * bar_axis_T).norm(), 0, 1e-12);
}

TEST(CheckCliTest, HelpAndVersion) {
  CliResult help = RunLama({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("check"), std::string::npos);
  CliResult version = RunLama({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("lama "), std::string::npos);
  CliResult usage = RunLama({"check"});
  EXPECT_EQ(usage.exit_code, 2);
  CliResult unknown = RunLama({"frobnicate"});
  EXPECT_EQ(unknown.exit_code, 2);
}

TEST(CheckCliTest, MissingFileIsBadInput) {
  CliResult r = RunLama({"check", "scenes/no_such_scene.yaml"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("scenes/no_such_scene.yaml: error: no such file"), std::string::npos)
      << r.err;
}

// A LLAMA program is not a LAMA description: check says which command reads it.
TEST(CheckCliTest, AProgramIsPointedToExec) {
  CliResult r = RunLama({"check", "scenarios/programs/rod_on_pin_force.llama"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("scenarios/programs/rod_on_pin_force.llama: error: expected a scene, robot "
                       "or scenario (YAML); a LLAMA program is checked by lama exec"),
            std::string::npos)
      << r.err;
}

// Every file in tests/data/bad starts with "# expect: LINE:COL: message": `lama check` must exit
// 2 and print "FILE:LINE:COL: error: message..." on stderr.
class BadInputTest : public ::testing::TestWithParam<std::string> {};

TEST_P(BadInputTest, RefusedWithLocatedMessage) {
  const std::string rel = "tests/data/bad/" + GetParam();
  std::ifstream in(SourcePath(rel));
  std::string first;
  std::getline(in, first);
  const std::string tag = "# expect: ";
  ASSERT_EQ(first.rfind(tag, 0), 0u) << rel << " lacks an '# expect:' line";
  const std::string expect = first.substr(tag.size());
  const std::size_t colon2 = expect.find(':', expect.find(':') + 1);
  const std::string where = expect.substr(0, colon2);     // LINE:COL
  const std::string message = expect.substr(colon2 + 2);  // after ": "
  const auto start = std::chrono::steady_clock::now();
  CliResult r = RunLama({"check", rel}, 30);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const std::string located = rel + ":" + where + ": error: " + message;
  EXPECT_NE(r.err.find(located), std::string::npos)
      << "expected: " << located << "\ngot: " << r.err;
  EXPECT_LT(seconds, 5.0) << "refusing bad input must be quick";
}

std::vector<std::string> BadFiles() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(SourcePath("tests/data/bad"))) {
    if (e.path().extension() == ".yaml") out.push_back(e.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

INSTANTIATE_TEST_SUITE_P(Files, BadInputTest, ::testing::ValuesIn(BadFiles()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string n = param_info.param.substr(0, param_info.param.size() - 5);
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

TEST(CheckCliTest, AliasBombIsRefusedInBoundedMemory) {
  // Expanded, the bomb would have 9^10 nodes (tens of gigabytes); refused, it costs what reading
  // a small file costs.
  CliResult r = RunLama({"check", "tests/data/bad/alias_bomb.yaml"}, 30);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_LT(r.max_rss_kb, 200 * 1024) << "peak memory " << r.max_rss_kb << " KiB";
  EXPECT_LT(r.wall_s, 5.0);
}

}  // namespace
}  // namespace lama::testing
