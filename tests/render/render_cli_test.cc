// End to end: `lama render` on the shipped scenes and scenarios, and its errors.

#include <gtest/gtest.h>

#include <filesystem>

#include "engine/model/loader.h"
#include "renders/png_io.h"
#include "renders/renderer.h"
#include "tests/e2e/cli_runner.h"
#include "tests/render/golden_util.h"

namespace lama::render {
namespace {

using lama::testing::CliResult;
using lama::testing::RunLama;
using lama::testing::SourcePath;

std::string OutPath(const std::string& name) {
  const std::string p = testing::TestOutputDir() + "/cli_" + name + ".png";
  std::filesystem::remove(p);
  return p;
}

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(RenderCliTest, ClosesUpOnTheRodOverThePin) {
  const std::string out = OutPath("rod_closeup");
  const CliResult r = RunLama({"render", "scenarios/rod_on_pin.yaml", "--camera", "closeup",
                               "--size", "320x240", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "wrote " + out)) << r.out;
  const Image image = ReadPng(out);
  EXPECT_EQ(image.width, 320);
  EXPECT_EQ(image.height, 240);
}

TEST(RenderCliTest, DrawsTheSamePixelsAsTheLibrary) {
  const std::string out = OutPath("same_pixels");
  const CliResult r = RunLama(
      {"render", "scenarios/rod_on_pin.yaml", "--size", "200x150", "--no-overlays", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Scenario s = LoadScenario(SourcePath("scenarios/rod_on_pin.yaml"));
  RenderOptions o;
  o.width = 200;
  o.height = 150;
  o.overlays.time = o.overlays.statement = o.overlays.forces = o.overlays.contacts = false;
  Renderer renderer(s.scene, &s.robot, o);
  const Image expected =
      renderer.Render(InitialSnapshot(s.scene, &s.robot), CameraOptions::Overview());
  EXPECT_EQ(ReadPng(out).rgba, expected.rgba);
}

TEST(RenderCliTest, SceneWithoutRobotDrawsNoHandAndSaysSo) {
  const std::string out = OutPath("no_robot");
  const CliResult r = RunLama(
      {"render", "scenes/piston_start.yaml", "--size", "160x120", "--samples", "0", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.err, "the hand is not drawn")) << r.err;
  const CliResult with =
      RunLama({"render", "scenes/piston_start.yaml", "--robot", "robots/little_robot.yaml",
               "--size", "160x120", "--no-cutaway", "--no-overlays", "--out", out});
  EXPECT_EQ(with.exit_code, 0) << with.err;
  EXPECT_FALSE(Contains(with.err, "not drawn"));
}

struct BadCase {
  std::vector<std::string> args;
  std::string expected;  // in stderr
};

TEST(RenderCliTest, BadInputExitsWithTwoAndSaysWhy) {
  const std::string out = OutPath("bad");
  const std::vector<BadCase> cases = {
      {{"--size", "640"}, "--size: error: expected WIDTHxHEIGHT"},
      {{"--size", "8x8"}, "width must be within [16, 4096]"},
      {{"--camera", "side"}, "--camera: error: expected overview or closeup"},
      {{"--elevation", "95"}, "--elevation: error: elevation must be within (-90, 90) deg"},
      {{"--camera", "closeup", "--field", "0"}, "--field: error: close-up field must be"},
      {{"--samples", "3"}, "--samples: error: samples must be 0, 2 or 4"},
      {{"--focus", "1", "2"}, "--focus"},
  };
  for (const BadCase& c : cases) {
    std::vector<std::string> args = {"render", "scenarios/rod_on_pin.yaml", "--out", out};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const CliResult r = RunLama(args);
    EXPECT_EQ(r.exit_code, 2) << c.expected << "\n" << r.err;
    EXPECT_TRUE(Contains(r.err, c.expected)) << "expected '" << c.expected << "' in:\n" << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  const CliResult r =
      RunLama({"render", "scenarios/rod_on_pin.yaml", "--out", "/nonexistent/x.png"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "/nonexistent/x.png: error: cannot write PNG")) << r.err;
}

TEST(RenderCliTest, BadFilesExitWithTwo) {
  CliResult r = RunLama({"render", "no/such/file.yaml"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = RunLama({"render", "robots/little_robot.yaml"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "got a robot file")) << r.err;
  r = RunLama({"render", "tests/data/bad/yaml_syntax.yaml"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "tests/data/bad/yaml_syntax.yaml:")) << r.err;
  r = RunLama({"render", "scenes/piston_start.yaml", "--robot", "scenes/materials.yaml"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
}

TEST(RenderCliTest, HelpListsTheOptions) {
  const CliResult r = RunLama({"render", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* opt : {"--out", "--camera", "--size", "--robot", "--focus", "--samples",
                          "--no-cutaway", "--no-overlays"}) {
    EXPECT_TRUE(Contains(r.out, opt)) << opt;
  }
}

}  // namespace
}  // namespace lama::render
