// The feedback planner on the rod-on-pin insertion (thesis V.4, Fig 5.12): the shape of the
// generated DROP-INTO, the numbers following the geometry, infeasible prerequisites, the golden
// program and predictions, and the error policy.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/common/units.h"
#include "engine/model/loader.h"
#include "engine/spatial/world.h"
#include "llama_runtime/checker.h"
#include "planner/feedback/compiler.h"
#include "planner/feedback/insert_setup.h"
#include "planner/feedback/pick_place_steps.h"
#include "tests/e2e/cli_runner.h"

namespace lama::feedback {
namespace {

namespace fs = std::filesystem;

std::string Src(const std::string& rel) { return std::string(LAMA_SOURCE_DIR) + "/" + rel; }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

// A copy of the shipped scenes, robot and rod-on-pin scenario in a temporary tree, with
// `edits` (old, new) applied to scenes/enya15_parts.yaml: a scene variant.
std::string VariantScenario(const std::string& name,
                            const std::vector<std::pair<std::string, std::string>>& edits,
                            const std::string& scenario_file = "rod_on_pin.yaml") {
  const fs::path dir = fs::path(LAMA_BINARY_DIR) / "tmp" / ("lama_feedback_" + name);
  fs::remove_all(dir);
  for (const char* sub : {"scenes", "robots", "scenarios"}) fs::create_directories(dir / sub);
  for (const auto& e : fs::directory_iterator(Src("scenes"))) {
    if (e.path().extension() == ".yaml")
      fs::copy_file(e.path(), dir / "scenes" / e.path().filename());
  }
  fs::copy_file(Src("robots/little_robot.yaml"), dir / "robots/little_robot.yaml");
  fs::copy_file(Src("scenarios/" + scenario_file), dir / "scenarios" / scenario_file);
  fs::copy(Src("scenarios/strategies"), dir / "scenarios/strategies");
  std::string parts = ReadFile((dir / "scenes/enya15_parts.yaml").string());
  for (const auto& [from, to] : edits) {
    const std::size_t at = parts.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) parts.replace(at, from.size(), to);
  }
  WriteFile((dir / "scenes/enya15_parts.yaml").string(), parts);
  return (dir / "scenarios" / scenario_file).string();
}

CompileResult CompileFile(const std::string& scenario_path, const ErrorPolicy& policy = {},
                          const std::string& strategies = Src("scenarios/strategies")) {
  const Scenario scenario = LoadScenario(scenario_path);
  const StrategyLibrary lib = StrategyLibrary::LoadDirectory(strategies);
  return Compile(scenario, lib, policy, "scenarios/rod_on_pin.yaml");
}

const PlannedMotion& MotionEnding(const CompileResult& r, const std::string& suffix) {
  for (const PlannedMotion& m : r.operations.at(0).motions) {
    if (m.label.size() >= suffix.size() &&
        m.label.compare(m.label.size() - suffix.size(), suffix.size(), suffix) == 0)
      return m;
  }
  throw std::runtime_error("no motion " + suffix);
}

// The generated code of one motion (from its strategy comment to the next one).
std::string CodeOf(const CompileResult& r, const std::string& label_suffix) {
  const std::string key = label_suffix + "  (strategy step";
  const std::size_t at = r.program.find(key);
  if (at == std::string::npos) return "";
  const std::size_t next = r.program.find("\n;; INSERT", at + 1);
  return r.program.substr(at, next == std::string::npos ? std::string::npos : next - at);
}

TEST(FeedbackCompileTest, DropIntoHasTheShapeOfFig512) {
  const CompileResult r = CompileFile(Src("scenarios/rod_on_pin.yaml"));
  // ROTATE: 0.1 rad guarded by RFORCE, any contact an ERROR.
  const PlannedMotion& rot = MotionEnding(r, "DROP-INTO/ROTATE");
  EXPECT_EQ(rot.axis, Axis::kRZ);
  EXPECT_NEAR(rot.amount, 0.1, 1e-12);
  const std::string rot_code = CodeOf(r, "DROP-INTO/ROTATE");
  EXPECT_NE(rot_code.find("(CHANGE R BY 0.1000 WHILE (RFORCE < "), std::string::npos) << rot_code;
  EXPECT_NE(rot_code.find("(COND ((CONTACT?) (ERROR"), std::string::npos) << rot_code;
  // SHIFT: a computed distance with its contact test.
  const PlannedMotion& shift = MotionEnding(r, "DROP-INTO/SHIFT");
  EXPECT_EQ(shift.axis, Axis::kY);
  EXPECT_LT(shift.amount, 0.0);  // LEFT-OF (PEG CENTER) (HOLE CENTER): the hole goes to -y
  const std::string shift_code = CodeOf(r, "DROP-INTO/SHIFT");
  EXPECT_NE(shift_code.find("(CHANGE Y BY -0."), std::string::npos) << shift_code;
  EXPECT_NE(shift_code.find("WHILE (YFORCE > (- "), std::string::npos) << shift_code;
  EXPECT_NE(shift_code.find("(COND ((CONTACT?"), std::string::npos) << shift_code;
  // LANDING: past the last possible contact with the pin, (CONTACT? X ...) and (T (ERROR)).
  const PlannedMotion& land = MotionEnding(r, "DROP-INTO/LANDING");
  EXPECT_TRUE(land.must_contact);
  EXPECT_EQ(land.guard_parameter, "detect-contact");
  double last = -1e9;
  bool pin = false;
  for (const PredictedContact& c : land.contacts) {
    if (c.role == ContactRole::kDesired) {
      last = std::max(last, c.axis_range.hi);
      pin |= c.world.part == "PISTON-PIN";
    }
  }
  EXPECT_TRUE(pin);
  EXPECT_GE(land.end, last - 1e-9);
  const std::string land_code = CodeOf(r, "DROP-INTO/LANDING");
  EXPECT_NE(land_code.find("WHILE (XFORCE < \"detect-contact\")"), std::string::npos) << land_code;
  EXPECT_NE(land_code.find("(COND ((CONTACT? X -0."), std::string::npos) << land_code;
  EXPECT_NE(land_code.find("(T (ERROR"), std::string::npos) << land_code;
  // The program passes the LLAMA checker.
  const Scenario scenario = LoadScenario(Src("scenarios/rod_on_pin.yaml"));
  const llama::CheckResult check = llama::ReadAndCheck(
      r.program, "gen.llama", scenario.robot, llama::ParameterTable::FromRobot(scenario.robot));
  EXPECT_TRUE(check.ok()) << (check.errors.empty() ? "" : check.errors[0].ToString());
}

TEST(FeedbackCompileTest, ShiftIsTheMidpointOfTheLegalRange) {
  // V.4: LEFT-OF puts the hole center below -E; LANDING's CONTACT needs the tilted mouth over the
  // pin's face: center >= -(r_pin + r_hole cos t) - h sin t + E. The midpoint of the two.
  const CompileResult r = CompileFile(Src("scenarios/rod_on_pin.yaml"));
  const double t = 0.1, r_pin = 0.0805, r_hole = 0.081, h = 0.08, E = 0.01;
  const double lo = -(r_pin + r_hole * std::cos(t)) - h * std::sin(t) + E, hi = -E;
  EXPECT_NEAR(MotionEnding(r, "DROP-INTO/SHIFT").amount, 0.5 * (lo + hi), 1e-6);
}

// A scene variant whose DROP-INTO tilts by `tilt` rad instead of 0.1 (the strategy file edited in
// the variant's tree, as a user would): returns the scenario's path.
std::string TiltVariant(const std::string& name, const std::string& tilt) {
  const std::string path = VariantScenario(name, {});
  const fs::path lisp = fs::path(path).parent_path() / "strategies/peg_in_hole.lisp";
  std::string text = ReadFile(lisp.string());
  for (std::size_t at; (at = text.find("(RADIAN 0.1)")) != std::string::npos;)
    text.replace(at, 12, "(RADIAN " + tilt + ")");
  WriteFile(lisp.string(), text);
  return path;
}

TEST(FeedbackCompileTest, AShallowTiltMovesTheShiftOffTheMidpoint) {
  // Tilted 0.05 rad, the legal range is as V.4 gives it (ShiftIsTheMidpointOfTheLegalRange), but
  // from its midpoint the peg's tip lands beyond the tilted rim and the edge scans after the
  // landing would meet nothing (V.3.1's backward relaxation, found by sampling): the shift is
  // the midpoint of the legal shifts from which both scans meet the peg, nearer the axis.
  const std::string path = TiltVariant("tilt_005", "0.05");
  const CompileResult r =
      CompileFile(path, {}, (fs::path(path).parent_path() / "strategies").string());
  const double t = 0.05, r_pin = 0.0805, r_hole = 0.081, h = 0.08, E = 0.01;
  const double lo = -(r_pin + r_hole * std::cos(t)) - h * std::sin(t) + E, hi = -E;
  const double d = MotionEnding(r, "DROP-INTO/SHIFT").amount;
  EXPECT_GT(d, 0.5 * (lo + hi) + 0.01) << "not moved off the midpoint " << 0.5 * (lo + hi);
  EXPECT_LT(d, hi);
  bool said = false;
  for (const std::string& line : r.explain)
    said =
        said || line.find(fmt::format("from the midpoint {:.4f} the edge scans would meet nothing",
                                      0.5 * (lo + hi))) != std::string::npos;
  EXPECT_TRUE(said);
  // The shift chosen works: without noise the program puts the rod on the pin.
  const fs::path prog = fs::path(path).parent_path() / "tilt.llama";
  WriteFile(prog.string(), r.program);
  const testing::CliResult run =
      testing::RunLama({"exec", prog.string(), "--scenario", path, "--no-noise", "--json"});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_TRUE(nlohmann::json::parse(run.out).at("goal_met").get<bool>()) << run.out;
  // ... and the midpoint would not: shifted there, the first edge scan meets nothing.
  std::string mid = r.program;
  const std::string shift = fmt::format("(CHANGE Y BY {:.4f} ", d);
  ASSERT_NE(mid.find(shift), std::string::npos) << shift;
  mid.replace(mid.find(shift), shift.size(), fmt::format("(CHANGE Y BY {:.4f} ", 0.5 * (lo + hi)));
  WriteFile(prog.string(), mid);
  const testing::CliResult run_mid =
      testing::RunLama({"exec", prog.string(), "--scenario", path, "--no-noise"});
  EXPECT_EQ(run_mid.exit_code, 1) << run_mid.out << run_mid.err;
  EXPECT_NE(run_mid.err.find("MATE/EDGE+: no contact"), std::string::npos) << run_mid.err;
}

TEST(FeedbackCompileTest, ATiltTooShallowForTheRimIsRefused) {
  // Tilted 0.03 rad, from no legal shift does the tip land inside the rim: `lama compile` exits
  // 3 naming the strategy step.
  const std::string path = TiltVariant("tilt_003", "0.03");
  const testing::CliResult c = testing::RunLama(
      {"compile", path, "-o", (fs::path(path).parent_path() / "p.llama").string()});
  EXPECT_EQ(c.exit_code, 3) << c.out << c.err;
  EXPECT_NE(c.err.find("peg_in_hole.lisp:28:3: INSERT/DO/PEG-IN-HOLE/DROP/DROP-INTO/SHIFT: from no "
                       "legal displacement"),
            std::string::npos)
      << c.err;
  EXPECT_FALSE(fs::exists(fs::path(path).parent_path() / "p.llama"));
}

TEST(FeedbackCompileTest, DistancesFollowTheGeometry) {
  const CompileResult base = CompileFile(Src("scenarios/rod_on_pin.yaml"));
  // A looser hole (radius 0.081 -> 0.083): the legal shift range's far end moves out by
  // 0.002 cos(0.1), the midpoint by half that.
  const CompileResult loose = CompileFile(VariantScenario(
      "clearance",
      {{"radius: 0.081                                 # [T]\n        length: 0.16",
        "radius: 0.083                                 # [T]\n        length: 0.16"}}));
  EXPECT_NEAR(
      MotionEnding(loose, "DROP-INTO/SHIFT").amount - MotionEnding(base, "DROP-INTO/SHIFT").amount,
      -0.5 * 0.002 * std::cos(0.1), 1e-6);
  // A longer pin (0.55 -> 0.59, centered in the same place): its tip is 0.02 nearer the rod, so
  // the landing starts 0.02 nearer it and ends at the same place relative to the tip; the push
  // ends where the bar meets the jaws, 0.02 farther from the tip.
  const CompileResult longer = CompileFile(VariantScenario(
      "pin_length",
      {{"length: 0.55        # [C] a little under", "length: 0.59        # [C] a little under"}}));
  const PlannedMotion& l0 = MotionEnding(base, "DROP-INTO/LANDING");
  const PlannedMotion& l1 = MotionEnding(longer, "DROP-INTO/LANDING");
  EXPECT_NEAR(l1.start - l0.start, 0.02, 1e-6);
  EXPECT_NEAR(l1.end, l0.end, 2e-3);
  EXPECT_NEAR(l1.amount - l0.amount, -0.02, 2e-3);
  EXPECT_NEAR(MotionEnding(longer, "PUSH-INTO/PUSH").end - MotionEnding(base, "PUSH-INTO/PUSH").end,
              0.02, 2e-3);
  // A longer small end (0.16 -> 0.20): the tilted mouth is 0.02 farther from the hole's center,
  // so the landing's contact range moves 0.02 cos(0.1) back and the shift by -0.02 sin(0.1) / 2.
  const CompileResult deep = CompileFile(VariantScenario(
      "hole_length",
      {{"length: 0.16                                  # [T]\n        link: {to: BAR, offset: [0, "
        "0, -0.444]",
        "length: 0.20                                  # [T]\n        link: {to: BAR, offset: [0, "
        "0, -0.444]"},
       {"length: 0.16                                  # [T]\n        link: {to: PIN-END-CYL}",
        "length: 0.20                                  # [T]\n        link: {to: PIN-END-CYL}"}}));
  EXPECT_NEAR(
      MotionEnding(deep, "DROP-INTO/SHIFT").amount - MotionEnding(base, "DROP-INTO/SHIFT").amount,
      -0.5 * 0.02 * std::sin(0.1), 1e-6);
  EXPECT_NEAR(MotionEnding(deep, "DROP-INTO/LANDING").end - l0.end, -0.02 * std::cos(0.1), 3e-3);
}

TEST(FeedbackCompileTest, MateScansWithTheApproachForceAndSlidesInSteps) {
  const CompileResult r = CompileFile(Src("scenarios/rod_on_pin.yaml"));
  // EDGE+/EDGE-: the rim comes back onto the face head on, so XFORCE guards the z scans too.
  const std::string edge = CodeOf(r, "MATE/MATE/EDGE+");
  EXPECT_NE(edge.find("WHILE (AND (XFORCE < \"edge-finding-force\") (ZFORCE"), std::string::npos)
      << edge;
  // The scan goes past the last possible edge; where that range overlaps the rod's bar coming
  // down on the pin's face (both widened by the vertical uncertainty) the bar is predicted as an
  // ambiguous accidental contact (Fig 5.13), not tested by position.
  const PlannedMotion& e1 = MotionEnding(r, "MATE/MATE/EDGE+");
  for (const PredictedContact& c : e1.contacts) {
    if (c.moving.component != "BAR") continue;
    EXPECT_EQ(c.role, ContactRole::kAccidental);
    EXPECT_TRUE(c.ambiguous);
    EXPECT_NE(edge.find("overlaps the desired contact: ambiguous"), std::string::npos) << edge;
  }
  // CONTACT: a PROG loop of steps of E with z complying, ending within 2E past the wall.
  const std::string side = CodeOf(r, "MATE/MATE/CONTACT");
  EXPECT_NE(side.find("(PROG (N F)"), std::string::npos) << side;
  EXPECT_NE(side.find("(ZFORCE = 0.)"), std::string::npos) << side;
  EXPECT_NE(side.find("(GO STEP)"), std::string::npos) << side;
  const PlannedMotion& c = MotionEnding(r, "MATE/MATE/CONTACT");
  EXPECT_NEAR(c.step, 0.01, 1e-9);
  ASSERT_EQ(c.contacts.size(), 1u);
  EXPECT_EQ(c.contacts[0].moving.ToString(), "PISTON-ROD/PIN-END-HOLE/SIDE");
  EXPECT_EQ(c.contacts[0].world.ToString(), "PISTON-PIN/PIN/SIDE");
  // The range: from E + the swing s before the wall to 2E + s after it (the slide goes +y).
  ASSERT_GT(c.amount, 0);
  const spatial::Interval range = c.contacts[0].axis_range;
  const double swing = (range.hi - range.lo - 3 * c.step) / 2;
  EXPECT_GE(swing, 0);
  const double wall = range.lo + c.step + swing;
  // The wall from the two cylinders: (0.081 + x sin 0.1) / cos 0.1 - 0.0805, x the landing's
  // depth.
  const double landed = -0.0755;  // about: the tip's edge dips into the tilted mouth
  EXPECT_NEAR(wall, (0.081 + landed * std::sin(0.1)) / std::cos(0.1) - 0.0805, 2e-3);
  // A step stopped before the range is a catch, not the wall: the slide steps on, guarded by the
  // force MATE's turn back keeps (its YFORCE servo in the strategy).
  ASSERT_TRUE(c.pass_before.has_value());
  EXPECT_DOUBLE_EQ(*c.pass_before, range.lo);
  EXPECT_EQ(c.pass_guard_parameter, "maintain-contact");
  EXPECT_NE(side.find("(YFORCE > F)"), std::string::npos) << side;
  EXPECT_NE(side.find(fmt::format("(COND ((AND (CONTACT?) (> (GETMF 'YPOS) {:.4f})) (RETURN T)))",
                                  range.lo)),
            std::string::npos)
      << side;
  EXPECT_NE(side.find("(COND ((CONTACT?) (SETQ F \"maintain-contact\")))"), std::string::npos)
      << side;
  // After the turn back the hole's center reads on the fit's axis within E + the swing + the
  // clearance 0.0005 + two resolution steps (0.001 in), or the hole is beside the peg.
  const std::string turn = CodeOf(r, "MATE/MATE/MATE");
  EXPECT_NE(turn.find(fmt::format("(COND ((> (ABS (- (GETMF 'YPOS) 0.0000)) {:.4f}) (ERROR "
                                  "\"INSERT/DO/PEG-IN-HOLE/MATE/MATE/MATE: the hole is not on the "
                                  "peg: stopped at Y\"",
                                  c.step + swing + 0.0005 + 0.002)),
            std::string::npos)
      << turn;
  // A looser hole (0.081 -> 0.083) moves the wall out by 0.002 / cos(0.1).
  const CompileResult loose = CompileFile(VariantScenario(
      "clearance_wall",
      {{"radius: 0.081                                 # [T]\n        length: 0.16",
        "radius: 0.083                                 # [T]\n        length: 0.16"}}));
  EXPECT_NEAR(
      MotionEnding(loose, "MATE/MATE/CONTACT").contacts.at(0).axis_range.Center() - range.Center(),
      0.002 / std::cos(0.1), 1e-3);
}

TEST(FeedbackCompileTest, APegWiderThanTheHoleIsInfeasible) {
  const std::string path =
      VariantScenario("fat_pin", {{"radius: 0.0805      # [T]", "radius: 0.0850      # [T]"}});
  // The jaws start closed on the pin: open them to its new width, or the scene is refused.
  const std::string scene =
      (fs::path(path).parent_path().parent_path() / "scenes" / "rod_over_pin.yaml").string();
  std::string text = ReadFile(scene);
  const std::size_t at = text.find("opening: 0.161");
  ASSERT_NE(at, std::string::npos);
  WriteFile(scene, text.replace(at, 14, "opening: 0.170"));
  try {
    CompileFile(path);
    FAIL() << "expected InfeasibleError";
  } catch (const InfeasibleError& e) {
    EXPECT_NE(std::string(e.what()).find("FITS-IN [PISTON-PIN] [PISTON-ROD PIN-END-HOLE]"),
              std::string::npos)
        << e.what();
  }
  // The CLI exits 3 naming it.
  const testing::CliResult r = testing::RunLama(
      {"compile", path, "-o", (fs::path(LAMA_BINARY_DIR) / "tmp" / "fat.llama").string(),
       "--strategies", Src("scenarios/strategies")});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("prerequisite (FITS-IN"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("radial clearance -0.004 in"), std::string::npos) << r.err;
}

// A compilation that fails mid-strategy still explains the motions planned before the failure:
// with the rod held to within 0.1 in, DROP-INTO's SHIFT has no legal displacement, after ROTATE.
TEST(FeedbackCompileTest, ExplainShowsTheMotionsPlannedBeforeAFailure) {
  const std::string path = VariantScenario("vague_hold", {});
  const std::string scene =
      (fs::path(path).parent_path().parent_path() / "scenes" / "rod_over_pin.yaml").string();
  std::string text = ReadFile(scene);
  const std::string from = "uncertainty: {position: 0.003, angle: 0.3 deg}";
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  WriteFile(scene, text.replace(at, from.size(), "uncertainty: {position: 0.1, angle: 0.3 deg}"));
  std::vector<std::string> so_far;
  try {
    Compile(LoadScenario(path), StrategyLibrary::LoadDirectory(Src("scenarios/strategies")), {},
            "rod_on_pin.yaml", &so_far);
    FAIL() << "expected InfeasibleError";
  } catch (const InfeasibleError& e) {
    EXPECT_NE(std::string(e.what()).find("DROP-INTO/SHIFT has no legal displacement"),
              std::string::npos)
        << e.what();
  }
  ASSERT_FALSE(so_far.empty());
  EXPECT_EQ(so_far.front().rfind("INSERT/DO/PEG-IN-HOLE/DROP/DROP-INTO/ROTATE: turn 0.1000 rad", 0),
            0u)
      << so_far.front();
  // The CLI prints them before it exits 3; without --explain it prints none.
  const std::string out = (fs::path(LAMA_BINARY_DIR) / "tmp" / "vague.llama").string();
  const testing::CliResult r = testing::RunLama({"compile", path, "-o", out, "--explain"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.out.find("why each number was chosen, up to the failure:\n  " + so_far.front()),
            std::string::npos)
      << r.out;
  const testing::CliResult quiet = testing::RunLama({"compile", path, "-o", out});
  EXPECT_EQ(quiet.exit_code, 3) << quiet.err;
  EXPECT_EQ(quiet.out.find("why each number"), std::string::npos) << quiet.out;
}

// A user's strategy file with a misspelt parameter generates a program the checker refuses: the
// CLI reports it at the strategy step it comes from (exit 2, nothing written), not as a bug.
TEST(FeedbackCompileTest, AStrategyThatDoesNotCheckIsReportedAtItsStep) {
  const fs::path dir = fs::path(LAMA_BINARY_DIR) / "tmp" / "lama_feedback_typo";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(Src("scenarios/strategies"), dir / "strategies");
  const std::string lisp = (dir / "strategies" / "peg_in_hole.lisp").string();
  std::string text = ReadFile(lisp);
  const std::string from = "(YFORCE = \"MAINTAIN-CONTACT\")";
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "(YFORCE = \"MAINTAIN-CONTACTT\")");
  WriteFile(lisp, text);
  int step_line = 1;
  for (std::size_t i = 0; i < at; ++i) step_line += text[i] == '\n' ? 1 : 0;
  const std::string out = (dir / "p.llama").string();
  const testing::CliResult r =
      testing::RunLama({"compile", Src("scenarios/rod_on_pin.yaml"), "-o", out, "--strategies",
                        (dir / "strategies").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(lisp + ":" + std::to_string(step_line) +
                       ":3: error: the program generated "
                       "for this strategy step does not "
                       "check: unknown parameter "
                       "\"maintain-contactt\""),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// The program and its predictions are written both or neither: a predictions file that cannot be
// written (its directory is missing) is refused before the program is written.
TEST(FeedbackCompileTest, ProgramAndPredictionsAreWrittenBothOrNeither) {
  const fs::path dir = fs::path(LAMA_BINARY_DIR) / "tmp" / "lama_feedback_both";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string program = (dir / "p.llama").string();
  const std::string predictions = (dir / "missing" / "p.json").string();
  const testing::CliResult r = testing::RunLama(
      {"compile", Src("scenarios/rod_on_pin.yaml"), "-o", program, "--predictions", predictions});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--predictions: error: cannot write " + predictions), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(program));
}

TEST(FeedbackCompileTest, AClearanceBeyondThePreReqIsInfeasible) {
  // PEG-IN-HOLE's (PRE-REQS (CLEARANCE < 0.01)): a hole 0.02 in too big.
  const std::string path = VariantScenario(
      "loose_fit", {{"radius: 0.081                                 # [T]\n        length: 0.16",
                     "radius: 0.1005                                # [T]\n        length: 0.16"}});
  try {
    CompileFile(path);
    FAIL() << "expected InfeasibleError";
  } catch (const InfeasibleError& e) {
    EXPECT_NE(std::string(e.what()).find("(CLEARANCE < 0.01) of PEG-IN-HOLE fails"),
              std::string::npos)
        << e.what();
  }
}

// `lama compile` as the regeneration command runs it (docs/strategies.md), compared with the
// checked-in program and predictions. Regenerate after an intended change (from the source
// directory), for NAME rod_on_pin and piston_assembly:
//   build/release/lama compile scenarios/NAME.yaml -o tests/feedback/golden/NAME.llama
//     --predictions tests/feedback/golden/NAME.predictions.json
// rod_on_pin has only a description, so the Assembly Planner completes it (INSERT, UNGRASP)
// first; piston_assembly is the whole piston plan (Fig 1.8's thirteen steps, 80 motions).
class FeedbackGoldenTest : public ::testing::TestWithParam<const char*> {};

TEST_P(FeedbackGoldenTest, ProgramAndPredictions) {
  const std::string name = GetParam();
  const fs::path dir = fs::path(LAMA_BINARY_DIR) / "tmp" / ("lama_feedback_golden_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const testing::CliResult r =
      testing::RunLama({"compile", "scenarios/" + name + ".yaml", "-o", (dir / "p.llama").string(),
                        "--predictions", (dir / "p.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadFile((dir / "p.llama").string()),
            ReadFile(Src("tests/feedback/golden/" + name + ".llama")));
  EXPECT_EQ(ReadFile((dir / "p.json").string()),
            ReadFile(Src("tests/feedback/golden/" + name + ".predictions.json")));
}

INSTANTIATE_TEST_SUITE_P(Scenarios, FeedbackGoldenTest,
                         ::testing::Values("rod_on_pin", "piston_assembly"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           return std::string(p.param);
                         });

// The objects standing in contact through each step (docs/predictions.md) follow the plan's state:
// the hand and what it grasps or holds, the vise and what it clamps, and the parts each INSERT
// has fitted together; and within a step the parts its motions press together: an INSERT's two
// parts from its landing on, a PUSH-INTO's peg and the vise while the push presses its end on the
// jaws.
// The plan's state moves the held part with the hand: its pose in the scene is the hand's times
// the grasp wherever the hand goes, as the parts it carries are (a stale pose would put it where
// it was grasped).
TEST(FeedbackPlanStateTest, TheHeldPartGoesWithTheHand) {
  const Scenario s = LoadScenario(Src("scenarios/rod_on_pin.yaml"));
  PlanState state = InitialPlanState(s);
  const int piston = state.scene.FindPart("PISTON");
  ASSERT_GE(piston, 0);
  state.held.part = piston;
  state.held.X_HP = state.X_WH().inverse() * state.PartPose(piston);
  const std::vector<int> resting = PartsOnTable(state, true);
  EXPECT_EQ(std::count(resting.begin(), resting.end(), piston), 1);
  EXPECT_EQ(PartsOnTable(state, false).size() + 1, resting.size());  // held: left out
  const RigidTransform X_WH(RotationZ(0.7), Eigen::Vector3d(0.5, -0.4, 2.0));
  state.SetHand(X_WH, state.scene.hand.opening);
  const RigidTransform X_WP = X_WH * state.held.X_HP;
  EXPECT_LT((state.PartPose(piston).translation() - X_WP.translation()).norm(), 1e-12);
  EXPECT_LT((state.PartPose(piston).rotation() - X_WP.rotation()).norm(), 1e-12);
  const std::vector<int> on = PartsOnTable(state, true);  // lifted off it
  EXPECT_EQ(std::count(on.begin(), on.end(), piston), 0);
}

// A part the placement's uncertainty lets reach a fixture may lean on it: the rod 0.01 in clear
// of each block of its stand, placed within 0.01 in and 1 deg (which moves its corners a few
// thousandths more), reaches them; with the blocks 0.005 in farther out, or the rod placed within
// 0.005 in, it does not.
TEST(FeedbackCompileTest, APartReachesTheFixturesItsUncertaintyLetsItTouch) {
  Scenario s = LoadScenario(Src("scenarios/piston_assembly.yaml"));
  const int rod = s.scene.FindPart("PISTON-ROD");
  const auto reaching = [&](const Scenario& sc) {
    return PartsReachingFixtures(InitialPlanState(sc));
  };
  EXPECT_EQ(reaching(s), std::vector<int>{rod});
  Scenario apart = s;
  for (Fixture& f : apart.scene.fixtures) {
    Eigen::Vector3d p = f.X_TF.translation();
    p.y() += p.y() > 0 ? 0.005 : -0.005;
    f.X_TF = RigidTransform(f.X_TF.rotation(), p);
  }
  EXPECT_TRUE(reaching(apart).empty());
  Scenario surer = s;
  for (Placement& pl : surer.scene.placements) {
    if (pl.part == rod) pl.uncertainty.position_radius = 0.005;
  }
  EXPECT_TRUE(reaching(surer).empty());
}

TEST(FeedbackCompileTest, StandingPairsFollowThePlanState) {
  const CompileResult r = CompileFile(Src("scenarios/piston_assembly.yaml"));
  using Pair = std::pair<std::string, std::string>;
  std::vector<std::pair<std::string, std::set<Pair>>> steps;  // (strategy, the pairs)
  for (const nlohmann::json& op : r.predictions.at("operations")) {
    std::set<Pair> pairs;  // the parts on the table and on fixtures left out: checked below
    for (const nlohmann::json& m : op.at("motions")) {
      if (!m.contains("standing")) continue;
      for (const nlohmann::json& p : m.at("standing"))
        if (p[1] != "TABLE" && p[0] != "FIXTURE") pairs.emplace(p[0], p[1]);
    }
    steps.emplace_back(op.at("strategy").get<std::string>(), pairs);
  }
  auto step = [&](const std::string& strategy, int nth) -> const std::set<Pair>& {
    for (const auto& [s, pairs] : steps) {
      if (s == strategy && nth-- == 0) return pairs;
    }
    ADD_FAILURE() << "no " << strategy;
    static const std::set<Pair> none;
    return none;
  };
  const Pair hand_pin{"HAND", "PISTON-PIN"}, vise_pin{"PISTON-PIN", "VISE"},
      pin_piston{"PISTON", "PISTON-PIN"}, pin_rod{"PISTON-PIN", "PISTON-ROD"},
      rod_piston{"PISTON", "PISTON-ROD"}, hand_piston{"HAND", "PISTON"};
  EXPECT_EQ(step("GRASP", 0), std::set<Pair>{hand_pin});  // the fingers close on the pin
  EXPECT_EQ(step("PLACE-IN-VISE", 0), (std::set<Pair>{hand_pin, vise_pin}));
  EXPECT_EQ(step("UNGRASP", 0), (std::set<Pair>{hand_pin, vise_pin}));
  EXPECT_EQ(step("GRASP", 1), (std::set<Pair>{vise_pin, hand_piston}));
  // The first INSERT puts the piston on the pin: after it the pair stands (and within it from
  // the landing on, below).
  EXPECT_EQ(step("UNGRASP", 1).count(pin_piston), 1u);
  // The rod goes onto the pin inside the piston: then all three stand together.
  EXPECT_EQ(step("INSERT", 1).count(pin_piston), 1u);
  const std::set<Pair>& push = step("PUSH-INTO", 0);
  EXPECT_EQ(push.count(pin_rod) + push.count(rod_piston) + push.count(pin_piston) +
                push.count(hand_piston),
            4u);
  // Within a step the pairs change at the motion that changes the state: the fingers touching the
  // pin on the way down would be an accident, and so would the hand touching it once it let go.
  auto motion = [&](const std::string& strategy, int nth, const std::string& last) {
    std::set<Pair> pairs;
    for (const nlohmann::json& op : r.predictions.at("operations")) {
      if (op.at("strategy") != strategy || nth-- != 0) continue;
      for (const nlohmann::json& m : op.at("motions")) {
        const std::string label = m.at("label");
        if (label.substr(label.rfind('/') + 1) != last || !m.contains("standing")) continue;
        for (const nlohmann::json& p : m.at("standing")) pairs.emplace(p[0], p[1]);
      }
    }
    return pairs;
  };
  EXPECT_EQ(motion("GRASP", 0, "DESCEND").count(hand_pin), 0u);
  EXPECT_EQ(motion("GRASP", 0, "CLOSE").count(hand_pin), 1u);
  EXPECT_EQ(motion("PLACE-IN-VISE", 0, "DESCEND").count(vise_pin), 0u);
  EXPECT_EQ(motion("PLACE-IN-VISE", 0, "CLAMP").count(vise_pin), 1u);
  EXPECT_EQ(motion("UNGRASP", 0, "OPEN").count(hand_pin), 1u);
  const Pair table_pin{"PISTON-PIN", "TABLE"}, table_piston{"PISTON", "TABLE"},
      table_rod{"PISTON-ROD", "TABLE"};
  const Pair fixture_rod{"FIXTURE", "PISTON-ROD"};
  EXPECT_EQ(motion("UNGRASP", 0, "RISE"),
            (std::set<Pair>{vise_pin, table_piston, table_rod, fixture_rod}));
  // Parts rest on the table until the hand takes them: the pin through its CLOSE and the rise
  // that lifts it off, not once it is carried; the piston again once it is put down.
  EXPECT_EQ(motion("GRASP", 0, "DESCEND").count(table_pin), 1u);
  EXPECT_EQ(motion("GRASP", 0, "CLOSE").count(table_pin), 1u);
  EXPECT_EQ(motion("PLACE-IN-VISE", 0, "RISE").count(table_pin), 1u);
  EXPECT_EQ(motion("PLACE-IN-VISE", 0, "TRAVEL-X").count(table_pin), 0u);
  EXPECT_EQ(motion("PLACE-IN-VISE", 0, "TRAVEL-X").count(table_piston), 1u);
  EXPECT_EQ(motion("APPROACH", 0, "RISE").count(table_piston), 1u);  // grasped from the table
  EXPECT_EQ(motion("APPROACH", 0, "TRAVEL-X").count(table_piston), 0u);
  EXPECT_EQ(motion("APPROACH", 0, "TRAVEL-X").count(table_rod), 1u);
  EXPECT_EQ(motion("UNGRASP", 3, "OPEN").count(table_piston), 1u);
  EXPECT_EQ(motion("UNGRASP", 3, "LOWER").count(table_piston), 0u);  // its desired contact
  // The rod stands in its stand 0.01 in clear of each block, placed within 0.01 in and 1 deg: it
  // may lean on either, until the hand takes it.
  EXPECT_EQ(motion("GRASP", 0, "DESCEND").count(fixture_rod), 1u);
  EXPECT_EQ(motion("GRASP", 2, "CLOSE").count(fixture_rod), 1u);
  EXPECT_EQ(motion("APPROACH", 1, "RISE").count(fixture_rod), 0u);
  EXPECT_EQ(motion("GRASP", 0, "DESCEND").count(Pair{"FIXTURE", "PISTON"}), 0u);
  // The rod stands on the pin inside the piston and may topple onto either finger (its swing
  // about the pin meets FINGER+ or FINGER- 0.14 rad over, before anything else): from the CLOSE
  // on the piston until the hand rises off it, not while the fingers come down to it.
  const Pair hand_rod{"HAND", "PISTON-ROD"};
  EXPECT_EQ(motion("GRASP", 3, "DESCEND").count(hand_rod), 0u);
  for (const char* last : {"CLOSE"})
    EXPECT_EQ(motion("GRASP", 3, last).count(hand_rod), 1u) << last;
  for (const char* last : {"PUSH", "SQUARE"})
    EXPECT_EQ(motion("PUSH-INTO", 0, last).count(hand_rod), 1u) << last;
  for (const char* last : {"LOWER", "OPEN", "RISE"})
    EXPECT_EQ(motion("UNGRASP", 3, last).count(hand_rod), 1u) << last;
  // Before the rod is on the pin nothing swings onto the hand: the piston hangs on the clamped pin
  // clear of the fingers that let it go.
  EXPECT_EQ(motion("UNGRASP", 1, "RISE").count(hand_piston), 0u);
  // The vise was opened to take the piston out; it stands on the pin again only where the push
  // presses the pin's end on the jaws' face, the square presses the piston's side there too, and
  // the back-off starts from there; after it, neither.
  const Pair vise_piston{"PISTON", "VISE"};
  EXPECT_EQ(motion("PUSH-INTO", 0, "DESCEND").count(vise_pin), 0u);
  EXPECT_EQ(motion("PUSH-INTO", 0, "PUSH").count(vise_pin), 1u);
  EXPECT_EQ(motion("PUSH-INTO", 0, "SQUARE").count(vise_pin), 1u);
  EXPECT_EQ(motion("PUSH-INTO", 0, "BACK-OFF").count(vise_pin), 1u);
  EXPECT_EQ(motion("PUSH-INTO", 0, "SQUARE").count(vise_piston), 1u);  // met at the push's end
  EXPECT_EQ(motion("PUSH-INTO", 0, "BACK-OFF").count(vise_piston), 1u);
  EXPECT_EQ(motion("UNGRASP", 3, "RISE").count(vise_pin) +
                motion("UNGRASP", 3, "RISE").count(vise_piston),
            0u);
  // An INSERT's two parts stand in contact from its landing on: the hole's rim rides on the
  // peg's face through MATE, and the push slides it along the peg. Before, a touch is an accident.
  for (const char* last : {"TRAVEL-X", "DESCEND", "ROTATE", "SHIFT", "LANDING"}) {
    EXPECT_EQ(motion("INSERT", 0, last).count(pin_piston), 0u) << last;
    EXPECT_EQ(motion("INSERT", 1, last).count(pin_rod), 0u) << last;
  }
  for (const char* last : {"EDGE+", "EDGE-", "CENTER", "CONTACT", "MATE", "PUSH"}) {
    EXPECT_EQ(motion("INSERT", 0, last).count(pin_piston), 1u) << last;
    EXPECT_EQ(motion("INSERT", 1, last).count(pin_rod), 1u) << last;
  }
}

TEST(FeedbackCompileTest, PredictionsListEveryMotionAndContact) {
  const CompileResult r = CompileFile(Src("scenarios/rod_on_pin.yaml"));
  const nlohmann::json& motions = r.predictions["operations"][0]["motions"];
  ASSERT_EQ(motions.size(), 9u);  // DROP-INTO 3, MATE 5, PUSH-INTO 1
  const nlohmann::json& land = motions[2];
  EXPECT_EQ(land["label"], "INSERT/DO/PEG-IN-HOLE/DROP/DROP-INTO/LANDING");
  EXPECT_EQ(land["expected_termination"], "FORCE");
  EXPECT_EQ(land["strategy_step"]["file"], Src("scenarios/strategies") + "/peg_in_hole.lisp");
  ASSERT_FALSE(land["contacts"].empty());
  const nlohmann::json& c = land["contacts"][0];
  EXPECT_EQ(c["world"].get<std::string>().rfind("PISTON-PIN/PIN/", 0), 0u);
  EXPECT_EQ(c["moving"].get<std::string>().rfind("PISTON-ROD/", 0), 0u);
  EXPECT_EQ(c["role"], "desired");
  EXPECT_LT(c["axis_range"][0].get<double>(), c["axis_range"][1].get<double>());
  // The program line of each motion holds its motion form.
  std::vector<std::string> lines;
  std::stringstream ss(r.program);
  for (std::string l; std::getline(ss, l);) lines.push_back(l);
  for (const nlohmann::json& m : motions) {
    const int line = m["program_line"].get<int>();
    ASSERT_GE(line, 1);
    ASSERT_LE(line, static_cast<int>(lines.size()));
    // (a motion made in steps sits indented inside its PROG loop)
    const std::string& text = lines[static_cast<std::size_t>(line - 1)];
    EXPECT_EQ(
        text.substr(text.find_first_not_of(' '))
            .rfind("(" + m["command"].get<std::string>() + " " + m["axis"].get<std::string>(), 0),
        0u)
        << m["label"] << ": " << text;
  }
}

TEST(FeedbackCompileTest, ThePolicyDecidesTheErrorBranches) {
  const ErrorPolicy policy = LoadErrorPolicyText(R"(lama: error-policy
defaults: {accidental-contact: fatal, missed-contact: fatal}
rules:
  - step: DROP-INTO/ROTATE
    decision: ignore
  - step: DROP-INTO/LANDING
    kind: missed-contact
    decision: correct
    action: '(ERROR "corrective action: retry the landing")'
)",
                                                 "policy.yaml");
  const CompileResult r = CompileFile(Src("scenarios/rod_on_pin.yaml"), policy);
  const std::string rot = CodeOf(r, "DROP-INTO/ROTATE");
  EXPECT_EQ(rot.find("(COND"), std::string::npos) << rot;
  EXPECT_NE(rot.find("ignored (policy.yaml:"), std::string::npos) << rot;
  EXPECT_NE(CodeOf(r, "DROP-INTO/LANDING").find("(T (ERROR \"corrective action"),
            std::string::npos);
  bool listed = false;
  for (const ErrorQuestion& q : r.questions)
    listed |= q.motion.ends_with("DROP-INTO/ROTATE") && q.decision == ErrorDecision::kIgnore;
  EXPECT_TRUE(listed);
}

TEST(FeedbackCompileTest, AMalformedPolicyIsLocated) {
  try {
    LoadErrorPolicyText("lama: error-policy\nrules:\n  - step: X\n    decision: maybe\n", "p.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.yaml:4:15"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ignore, fatal or correct"), std::string::npos);
  }
}

// The plan-level steps around an insertion (pick_place_steps.h), on the first half of the piston
// plan (scenarios/piston_on_pin.yaml: Fig 1.8's steps 1-6), compiled from the state each step
// leaves.
TEST(FeedbackPickPlaceTest, ThePistonPlansFirstHalfCompilesStepByStep) {
  const CompileResult r = CompileFile(Src("scenarios/piston_on_pin.yaml"));
  std::vector<std::string> strategies;
  for (const auto& op : r.predictions.at("operations"))
    strategies.push_back(op.at("strategy").get<std::string>());
  const std::vector<std::string> want = {"GRASP",    "PLACE-IN-VISE", "UNGRASP", "GRASP",
                                         "APPROACH", "INSERT",        "UNGRASP"};
  EXPECT_EQ(strategies, want);
  // The pin lying on the table is held end to end (LGSET[2], IV.8's preference): the fingers
  // close past its 0.55 in length, and their reading is checked against it.
  EXPECT_NE(r.program.find("(MOVE G TO 0.5260)"), std::string::npos);  // 0.55 - 2 x 0.002 - 0.02
  EXPECT_NE(r.program.find("(COND ((< (GETMF 'GPOS) 0.5390)"), std::string::npos);
  // The vise closes past the pin's diameter 0.161 and checks it.
  EXPECT_NE(r.program.find("(MOVE VG TO 0.1370)"), std::string::npos);
  // Clamped with its far end 0.045 behind the jaws (0.2 deep), so the far finger clears them: the
  // pin's center at V x = 0.275 - 0.245, over the vise at T x 2.0: the hand above T x 2.03.
  EXPECT_NE(r.program.find("(MOVE X TO 2.0300"), std::string::npos) << r.program;
  // The partial insertion stops where the pin is 0.25 in the hole: center = 0.25 - 0.589 / 2.
  EXPECT_NE(r.program.find("(MOVE X TO -0.0445 WITH"), std::string::npos);
  // The piston's pin-hole opens in its curved side, which bulges 0.0114 in past the rim: of the
  // shifts after which both edge scans meet the pin ([-0.1254, -0.0521], by sampling), the one the
  // lateral uncertainty 0.009 in from the end nearest the axis - not the legal range's midpoint
  // -0.0952, from which the slide climbs the bulge.
  EXPECT_NE(r.program.find("(CHANGE Y BY -0.0611 WHILE"), std::string::npos) << r.program;
  EXPECT_NE(r.program.find("lateral 0.009 in across the fit (0.037 along it"), std::string::npos);
  // The pin is clamped with the yaw it had on the table (2 deg; the fingers on its ends do not
  // square it): its tip, 0.275 in from its center, may sit 0.0098 in off. The probes after the
  // push allow for it: clearance 0.0005 + y accuracy 0.005 + 2 x 0.001 + 0.0098.
  EXPECT_NE(r.program.find("(COND ((CONTACT? Y -0.0173 0.0173))"), std::string::npos);
  // The landing on a curved mouth touches the body's side or the hole's rim: either is desired.
  EXPECT_NE(r.predictions.dump().find("\"PISTON/*/SIDE\""), std::string::npos);
  // Every transfer rises above the vise's jaws (top 1.2) before it travels.
  EXPECT_NE(r.program.find("(MOVE Z TO 1.3855"), std::string::npos);
  // The program reads back through the LLAMA checker.
  const Scenario scenario = LoadScenario(Src("scenarios/piston_on_pin.yaml"));
  const llama::CheckResult check = llama::ReadAndCheck(
      r.program, "pp.llama", scenario.robot, llama::ParameterTable::FromRobot(scenario.robot));
  EXPECT_TRUE(check.ok()) << (check.errors.empty() ? "" : check.errors[0].ToString());
}

TEST(FeedbackPickPlaceTest, TheNumbersFollowThePinsLength) {
  const std::string path = VariantScenario(
      "short_pin",
      {{"length: 0.55        # [C] a little under", "length: 0.50        # [C] a little under"}},
      "piston_on_pin.yaml");
  const CompileResult r = CompileFile(path);
  // End to end 0.50: the fingers close to 0.50 - 0.024; clamped 0.245 from its end, the center
  // is at V x 0.25 - 0.245: the hand above T x 2.005.
  EXPECT_NE(r.program.find("(MOVE G TO 0.4760)"), std::string::npos) << r.program;
  EXPECT_NE(r.program.find("(MOVE X TO 2.0050"), std::string::npos) << r.program;
}

// The predicted end of the motion labelled `label` (predictions.json: every operation's motions).
double PredictedEnd(const CompileResult& r, const std::string& label) {
  for (const auto& op : r.predictions.at("operations")) {
    for (const auto& m : op.at("motions")) {
      if (m.at("label") == label) return m.at("end").get<double>();
    }
  }
  throw std::runtime_error("no motion " + label);
}

TEST(FeedbackPickPlaceTest, TheGraspFollowsTheCavity) {
  // A shallower cavity (0.45 -> 0.41 deep, still open at the skirt's end) leaves a thicker crown:
  // the piston is heavier and its center of mass nearer the crown, and the hand, which grasps it
  // as near the center of gravity as its legal range allows (IV.6), goes that much lower (the
  // crown faces down on the table).
  const std::string path = VariantScenario(
      "shallow_cavity",
      {{"size: [0.469, 0.26, 0.45]\n        link: {to: BODY, offset: [0, 0, -0.05]}",
        "size: [0.469, 0.26, 0.41]\n        link: {to: BODY, offset: [0, 0, -0.07]}"},
       {"length: 0.45\n        link: {to: BODY, offset: [0, 0.045, -0.05]}",
        "length: 0.41\n        link: {to: BODY, offset: [0, 0.045, -0.07]}"},
       {"length: 0.45\n        link: {to: BODY, offset: [0, -0.045, -0.05]}",
        "length: 0.41\n        link: {to: BODY, offset: [0, -0.045, -0.07]}"}},
      "piston_on_pin.yaml");
  const Scenario base_s = LoadScenario(Src("scenarios/piston_on_pin.yaml"));
  const Scenario var_s = LoadScenario(path);
  const MassProperties m0 = base_s.scene.PartMass(base_s.scene.FindPart("PISTON"));
  const MassProperties m1 = var_s.scene.PartMass(var_s.scene.FindPart("PISTON"));
  // 0.04 in more of the cavity's section in cast iron (7.2 g/cm^3). The section is the union of
  // the box and the two circles, integrated across y from the shipped components.
  const Part& piston = base_s.scene.part(base_s.scene.FindPart("PISTON"));
  const Primitive& box = piston.component(piston.FindComponent("CAVITY-BOX")).primitive;
  const Component& left = piston.component(piston.FindComponent("CAVITY-LEFT"));
  const double r = left.primitive.radius, yc = std::abs(left.X_PC.translation().y());
  double section = 0;
  const int n = 200000;
  const double y_max = std::max(yc + r, box.size.y() / 2);
  for (int i = 0; i < n; ++i) {
    const double y = -y_max + 2 * y_max * (i + 0.5) / n;
    double half = std::abs(y) <= box.size.y() / 2 ? box.size.x() / 2 : 0.0;
    for (const double c : {yc, -yc})
      if (std::abs(y - c) < r) half = std::max(half, std::sqrt(r * r - (y - c) * (y - c)));
    section += 2 * half * (2 * y_max / n);
  }
  // (The mass adds back the holes' overlaps on a 64 x 64 grid of their sections, part.h: within
  // 1% here.)
  const double more = 0.04 * section * kCubicCmPerCubicInch * 7.2 / 1000;
  EXPECT_NEAR(m1.mass_kg - m0.mass_kg, more, 0.01 * more);
  EXPECT_GT(m1.com_P.z(), m0.com_P.z());
  const CompileResult base = CompileFile(Src("scenarios/piston_on_pin.yaml"));
  const CompileResult shallow = CompileFile(path);
  EXPECT_NEAR(PredictedEnd(shallow, "GRASP/PISTON/DOWN") - PredictedEnd(base, "GRASP/PISTON/DOWN"),
              -(m1.com_P.z() - m0.com_P.z()), 1e-3);
}

// The pin is picked up by its two end faces (LGSET[2]): the fingers center it along its axis to
// the g axis's accuracy, and clamped in the vise with that axis along the jaws it stays known
// there to that and the hand's accuracy when it put it down (PlacementUncertainty::along). The
// rod, held by its bar's faces across the fit, is centered along it by the fingers too. So its
// insertion (the plan's second INSERT) starts 2 x (pin + rod + axis accuracy) + 0.01 out from the
// pin's tip, numbers that follow the robot's g accuracy.
TEST(FeedbackPickPlaceTest, TheClampedPinIsKnownAlongItsAxisByTheGraspOnItsEnds) {
  for (const double g_acc : {0.002, 0.004}) {
    const std::string path = VariantScenario(
        "along_g" + std::to_string(static_cast<int>(g_acc * 1000)), {}, "piston_assembly.yaml");
    const fs::path robot = fs::path(path).parent_path().parent_path() / "robots/little_robot.yaml";
    std::string text = ReadFile(robot.string());
    const std::string from = "accuracy: 0.002, resolution: 0.001} # [C]\n  vry";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(),
                 fmt::format("accuracy: {}, resolution: 0.001}} # [C]\n  vry", g_acc));
    WriteFile(robot.string(), text);
    const Scenario scenario = LoadScenario(path);
    const double xy = scenario.robot.axis(Axis::kX).accuracy;
    const double rod_placement = 0.01 + xy;  // the rod's table placement + the grasp's x accuracy
    const double pin = g_acc + xy, rod = g_acc, along = pin + rod + xy;
    const CompileResult r = CompileFile(path);
    // The rod's approach, in the program's notes for the second INSERT.
    const std::size_t second = r.program.find("Plan step 8:");
    ASSERT_NE(second, std::string::npos);
    EXPECT_NE(
        r.program.find(fmt::format("its mouth {:.4g} in out from the free end", 2 * along + 0.01),
                       second),
        std::string::npos);
    // The rod's DROP-INTO explains the sum along the fit and, across it, the rod's placement in
    // the hand (what the fingers do not center).
    bool said_along = false, said_across = false;
    for (const std::string& line : r.explain) {
      if (line.rfind("INSERT/DO/PEG-IN-HOLE/DROP/DROP-INTO/ROTATE", 0) != 0) continue;
      said_along = said_along ||
                   line.find(fmt::format("({:.4g} along it = PISTON-PIN {:.4g} + PISTON-ROD {:.4g} "
                                         "+ axis accuracy {:.4g})",
                                         along, pin, rod, xy)) != std::string::npos;
      said_across = said_across || line.find(fmt::format("PISTON-ROD placement {:.4g}",
                                                         rod_placement)) != std::string::npos;
    }
    EXPECT_TRUE(said_along) << g_acc;
    EXPECT_TRUE(said_across) << g_acc;
  }
}

TEST(FeedbackPickPlaceTest, PartlyWithoutADepthIsRefused) {
  const std::string from = "(PARTLY (FITS-IN OBJ1 OBJ2) 0.25)";
  // The piston-on-pin plan with its PARTLY written `to`: bad input at its place in the plan
  // (exit 2), not an infeasible plan, with a message holding `fragment`.
  const auto refused = [&](const std::string& name, const std::string& to,
                           const std::string& fragment) {
    const std::string path = VariantScenario(name, {}, "piston_on_pin.yaml");
    std::string text = ReadFile(path);
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), to);
    WriteFile(path, text);
    try {
      CompileFile(path);
      FAIL() << "compiled: " << to;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_EQ(e.where().file, path);
    }
  };
  refused("partly_no_depth", "(PARTLY (FITS-IN OBJ1 OBJ2))", "gives no depth");
  // ... and so is a depth beyond the fit, at the depth.
  refused("partly_too_deep", "(PARTLY (FITS-IN OBJ1 OBJ2) 1.5)", "(PARTLY ... 1.5) cannot hold");
}

// The compiled program runs on the simulated robot without noise: the pin is picked up, clamped,
// let go; the piston picked up, carried, landed on the pin, mated and pushed 0.25 in onto it, the
// probes after the push find it on the pin, and the piston is let go: the goal is met.
TEST(FeedbackPickPlaceTest, TheCompiledFirstHalfPutsThePistonOnThePin) {
  const fs::path dir = fs::path(LAMA_BINARY_DIR) / "tmp" / "lama_feedback_pp_run";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string prog = (dir / "p.llama").string();
  const testing::CliResult c =
      testing::RunLama({"compile", Src("scenarios/piston_on_pin.yaml"), "-o", prog});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const testing::CliResult r = testing::RunLama(
      {"exec", prog, "--scenario", Src("scenarios/piston_on_pin.yaml"), "--no-noise", "--json"});
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GE(j.at("motions").get<int>(), 37) << r.out;
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(j.at("goal_met").get<bool>()) << r.out;
}

// Faults the generated grasp checks catch (issue #9): a pin that is not there, or 0.3 in off its
// declared place, leaves the fingers closed on nothing - a located ERROR at the GRASP's check, the
// run's exit 1; a missing piston the same at the second GRASP.
TEST(FeedbackPickPlaceTest, TheGraspChecksCatchMissingAndMisplacedParts) {
  const fs::path dir = fs::path(LAMA_BINARY_DIR) / "tmp" / "lama_feedback_pp_faults";
  struct Case {
    std::string fault, message;
  };
  for (const Case& c :
       {Case{"missing:PISTON-PIN", "GRASP/PISTON-PIN: the fingers closed on nothing"},
        Case{"offset:PISTON-PIN=0,0.3,0", "GRASP/PISTON-PIN: the fingers closed on nothing"},
        Case{"missing:PISTON", "GRASP/PISTON: the fingers closed on nothing"}}) {
    fs::remove_all(dir);
    const testing::CliResult r =
        testing::RunLama({"run", Src("scenarios/piston_on_pin.yaml"), "--seed", "1", "--out",
                          dir.string(), "--inject", c.fault});
    EXPECT_EQ(r.exit_code, 1) << c.fault << r.out << r.err;
    const std::string result = ReadFile((dir / "result.json").string());
    EXPECT_NE(result.find(c.message), std::string::npos) << c.fault << result;
    EXPECT_NE(result.find("\"line\""), std::string::npos) << result;
  }
}

// The centre of the desired contact predicted for the pick-and-place motion labelled `label`.
double ContactCenter(const CompileResult& r, const std::string& label) {
  for (const nlohmann::json& op : r.predictions.at("operations"))
    for (const nlohmann::json& m : op.at("motions"))
      if (m.at("label") == label)
        for (const nlohmann::json& c : m.at("contacts"))
          if (c.at("role") == "desired")
            return 0.5 *
                   (c.at("axis_range")[0].get<double>() + c.at("axis_range")[1].get<double>());
  throw std::runtime_error("no desired contact for " + label);
}

// Fig 1.8 whole: the pin into the vise, the piston partly onto it, the rod onto its tip inside the
// piston, the piston with both out of the vise, the pin pushed home against the closed jaws. The
// push goes as far as the pin sticks out of the piston: its length less the partial insertion's
// depth (from a standoff the same for both), a number that follows the plan's PARTLY.
// The piston, grasped as it hung on the clamped pin, is tilted in the fingers by 2 x clearance /
// the 0.06 in boss the pin bears on: PUSH-INTO's SQUARE presses it square against the jaws with
// twice the force that turns it in the fingers (2 mu F (w + h) / 6 over the lever down to the
// jaws' bottom edge), and the hand may go on by the tilt times that lever.
TEST(FeedbackPickPlaceTest, ThePushSquaresThePistonHeldTilted) {
  auto square = [](const std::string& path) {
    const CompileResult r = CompileFile(path);
    for (const nlohmann::json& op : r.predictions.at("operations"))
      for (const nlohmann::json& m : op.at("motions"))
        if (m.at("label") == "PUSH-INTO/PISTON-PIN/SQUARE") return m;
    ADD_FAILURE() << "no SQUARE in " << path;
    return nlohmann::json();
  };
  const nlohmann::json m = square(Src("scenarios/piston_assembly.yaml"));
  ASSERT_FALSE(m.is_null());
  // 2 x (2 x 0.9 x 15 N x (0.3 + 0.063) / 6) / 0.418 in: the patch is the piston's top 0.063 in in
  // the fingers, the jaws' bottom edge 0.2 in below the pin's end.
  EXPECT_NEAR(m.at("guard").at("threshold_n").get<double>(), 7.81, 0.01);
  EXPECT_TRUE(m.at("must_contact").get<bool>());
  EXPECT_EQ(m.at("expected_termination"), "FORCE");
  // A looser pin (clearance 0.0007 in instead of 0.0005): the piston hangs tilted more and the
  // squaring may travel further, by the difference of the tilts times the lever.
  const nlohmann::json loose = square(
      VariantScenario("loose_pin", {{"radius: 0.0805      # [T]", "radius: 0.0803      # [T]"}},
                      "piston_assembly.yaml"));
  ASSERT_FALSE(loose.is_null());
  auto width = [](const nlohmann::json& j) {
    const nlohmann::json& range = j.at("contacts").at(0).at("axis_range");
    return range[1].get<double>() - range[0].get<double>();
  };
  EXPECT_NEAR(width(loose) - width(m), (2 * 0.0007 / 0.06 - 2 * 0.0005 / 0.06) * 0.418, 2e-4);
}

// The rod's last push ends on the piston's boss; the piston hangs on the clamped pin, turned on
// it by the clearance over the boss it bears on (2 x 0.0005 / 0.06 rad), so the boss's face
// stands off its nominal place along the pin by up to that turn times its height from the pin's
// axis (the piston's crown, 0.30 in above it): the push's range begins that much sooner (it ends
// with the push). A looser pin (0.0007 in) turns it more, and the range begins sooner by the
// difference (within 5e-4: the simulated range itself moves by 2e-4 with the fit).
TEST(FeedbackPickPlaceTest, TheRodsPushAllowsForThePistonsTurnOnThePin) {
  auto bar_on_boss = [](const CompileResult& r) {
    for (const nlohmann::json& op : r.predictions.at("operations"))
      for (const nlohmann::json& m : op.at("motions")) {
        if (m.at("label") != "INSERT/DO/PEG-IN-HOLE/INSERT/PUSH-INTO/PUSH" ||
            m.at("plan_step").at("form").get<std::string>().find("ROD") == std::string::npos)
          continue;
        for (const nlohmann::json& c : m.at("contacts")) {
          if (c.at("moving") == "PISTON-ROD/BAR/BACK" && c.at("world") == "PISTON/CAVITY-BOX/FRONT")
            return std::optional<spatial::Interval>(spatial::Interval(
                c.at("axis_range")[0].get<double>(), c.at("axis_range")[1].get<double>()));
        }
      }
    return std::optional<spatial::Interval>();
  };
  const CompileResult nominal = CompileFile(Src("scenarios/piston_assembly.yaml"));
  const CompileResult loose = CompileFile(VariantScenario(
      "loose_pin_push", {{"radius: 0.0805      # [T]", "radius: 0.0803      # [T]"}},
      "piston_assembly.yaml"));
  const std::optional<spatial::Interval> a = bar_on_boss(nominal);
  const std::optional<spatial::Interval> b = bar_on_boss(loose);
  ASSERT_TRUE(a && b);
  EXPECT_NE(nominal.program.find("[PISTON]'s turn hanging on [PISTON-PIN] 0.005"),
            std::string::npos);
  EXPECT_NEAR(a->lo - b->lo, (2 * 0.0007 / 0.06 - 2 * 0.0005 / 0.06) * 0.30, 5e-4);
}

TEST(FeedbackPickPlaceTest, ThePistonPlanOfFig18Compiles) {
  const Scenario s = LoadScenario(Src("scenarios/piston_assembly.yaml"));
  const double pin_length =
      s.scene.part(s.scene.FindPart("PISTON-PIN")).component(0).primitive.length;
  std::vector<double> pushes;  // from the standoff to the piston's face, per depth
  for (const double depth : {0.25, 0.27}) {
    std::string path = Src("scenarios/piston_assembly.yaml");
    if (depth != 0.25) {
      path = VariantScenario("partly_027", {}, "piston_assembly.yaml");
      std::string text = ReadFile(path);
      const std::string from = "(PARTLY (FITS-IN OBJ1 OBJ2) 0.25)";
      ASSERT_NE(text.find(from), std::string::npos);
      text.replace(text.find(from), from.size(), "(PARTLY (FITS-IN OBJ1 OBJ2) 0.27)");
      WriteFile(path, text);
    }
    const CompileResult r = CompileFile(path);
    ASSERT_EQ(r.predictions.at("operations").size(), 15u) << depth;  // two INSERTs: approach + do
    // The pin lies free in the piston's bosses: its end meeting the jaws cannot be felt (its
    // friction, mu W, is far below the contact threshold), so there is no TOUCH and the push goes
    // from the standoff until the piston meets the face.
    const nlohmann::json* push = nullptr;
    bool touch = false;
    for (const nlohmann::json& op : r.predictions.at("operations"))
      for (const nlohmann::json& m : op.at("motions")) {
        if (m.at("label") == "PUSH-INTO/PISTON-PIN/PUSH") push = &m;
        touch = touch || m.at("label") == "PUSH-INTO/PISTON-PIN/TOUCH";
      }
    ASSERT_NE(push, nullptr);
    EXPECT_FALSE(touch);
    pushes.push_back(
        std::abs(ContactCenter(r, "PUSH-INTO/PISTON-PIN/PUSH") - push->at("start").get<double>()));
    EXPECT_GT(pushes.back(), pin_length - depth) << depth;
    // The rod's last push would end on the piston's boss, but the piston only hangs on the pin and
    // gives way long before the inserting force: it ends by position (or by TIME where the piston
    // holds after all), and a reading short of the contact's range means it jammed.
    for (const nlohmann::json& op : r.predictions.at("operations"))
      for (const nlohmann::json& m : op.at("motions"))
        if (m.at("label") == "INSERT/DO/PEG-IN-HOLE/INSERT/PUSH-INTO/PUSH" &&
            m.at("plan_step").at("form").get<std::string>().find("ROD") != std::string::npos) {
          EXPECT_FALSE(m.at("must_contact").get<bool>());
          EXPECT_EQ(m.at("expected_termination"), "POSITION|TIME");
        }
    EXPECT_NE(r.program.find("INSERT/DO/PEG-IN-HOLE/INSERT/PUSH-INTO/PUSH: stuck short of the fit"),
              std::string::npos);
    EXPECT_NE(r.program.find("(PUSH-INTO OBJ: [PISTON-PIN]"), std::string::npos);
    // The last UNGRASP: nothing but the hand holds the piston now, so it is first put down where
    // it started on the table (over its axis: the grasp is PGSET[1]) and lowered onto it.
    const Eigen::Vector3d start = spatial::NominalScenePoses(s.scene)
                                      .X_WP[static_cast<std::size_t>(s.scene.FindPart("PISTON"))]
                                      .translation();
    double x = 0, y = 0;
    std::string lowered_onto;
    for (const nlohmann::json& op : r.predictions.at("operations"))
      for (const nlohmann::json& m : op.at("motions")) {
        if (m.at("label") == "UNGRASP/PISTON/PUT-DOWN/TRAVEL-X") x = m.at("end").get<double>();
        if (m.at("label") == "UNGRASP/PISTON/PUT-DOWN/TRAVEL-Y") y = m.at("end").get<double>();
        if (m.at("label") == "UNGRASP/PISTON/PUT-DOWN/LOWER")
          lowered_onto = m.at("contacts").at(0).at("world").get<std::string>();
      }
    EXPECT_NEAR(x, start.x(), 1e-4);
    EXPECT_NEAR(y, start.y(), 1e-4);
    EXPECT_EQ(lowered_onto, "TABLE/TOP");
  }
  // The same standoff both times: the push is longer by what the shallower partial insertion left.
  ASSERT_EQ(pushes.size(), 2u);
  EXPECT_NEAR(pushes[0] - pushes[1], 0.27 - 0.25, 1e-4);
}

// The rod's DROP-INTO inside the piston's cavity: the V.4 midpoint of the legal shifts would put
// the rod's bar and small end against the cavity's wall; the shift stops short of where that may
// begin (V.2: the range of starts that avoids accidental contacts), and touches nothing.
// A part that only hangs on a horizontal pin by one of its holes gives way to a push along the pin
// under its wedged friction, mu W (1 + 2 d / t): the deeper the pin is in, the longer t, the
// smaller d and the less it takes. Off the pin's axis, or in the vise, it does not hang on it.
TEST(FeedbackPickPlaceTest, APartHangingOnThePinSlidesUnderItsWedgedFriction) {
  Scenario s = LoadScenario(Src("scenarios/piston_on_pin.yaml"));
  const int pin = s.scene.FindPart("PISTON-PIN");
  const int piston = s.scene.FindPart("PISTON");
  const Part& pp = s.scene.part(piston);
  const Component& hole = pp.component(pp.FindComponent("PIN-HOLE"));
  const Component& pc = s.scene.part(pin).component(0);
  CylinderFeature f;
  f.part = pin;
  f.component = 0;
  f.part_name = "PISTON-PIN";
  f.component_name = pc.name;
  f.radius = pc.primitive.radius;
  f.length = pc.primitive.length;
  const Eigen::Matrix3d along_x =
      Eigen::AngleAxisd(0.5 * kPi, Eigen::Vector3d::UnitY()).toRotationMatrix();
  f.X_WC = RigidTransform(along_x, Eigen::Vector3d(0, 0, 1));  // its tip at x = length / 2
  Placement* pl = nullptr;
  for (Placement& p : s.scene.placements)
    if (p.part == piston) pl = &p;
  ASSERT_NE(pl, nullptr);
  // The piston crown down, its hole on the pin `depth` from the tip, `dy` off its axis.
  auto hang = [&](double depth, double dy, PlacementFrame frame) {
    const Eigen::Matrix3d crown_down =
        Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Vector3d hole_T(0.5 * f.length - depth + 0.5 * hole.primitive.length, dy, 1.0);
    pl->frame = frame;
    pl->X_FP = RigidTransform(crown_down, hole_T - crown_down * hole.X_PC.translation());
    return HangingResistance(s, piston, f);
  };
  const std::optional<SlidingResistance> at25 = hang(0.25, 0.0, PlacementFrame::kTable);
  const std::optional<SlidingResistance> at27 = hang(0.27, 0.0, PlacementFrame::kTable);
  ASSERT_TRUE(at25.has_value());
  ASSERT_TRUE(at27.has_value());
  const double mu_w = s.scene.Friction(pp.material, s.scene.part(pin).material) *
                      s.scene.PartMass(piston).mass_kg * 9.80665;
  EXPECT_GT(at25->force_n, 2.0 * mu_w);  // wedged: the COM is off the short fit
  EXPECT_LT(at25->force_n, mu_w * (1 + 2 * (0.5 * hole.primitive.length) / 0.25));
  EXPECT_LT(at27->force_n, at25->force_n);
  EXPECT_LT(at25->force_n, s.robot.Parameter("inserting-force").value());
  EXPECT_FALSE(hang(0.25, 0.01, PlacementFrame::kTable).has_value());
  EXPECT_FALSE(hang(0.25, 0.0, PlacementFrame::kVise).has_value());
}

TEST(FeedbackPickPlaceTest, TheRodsShiftStaysClearOfTheCavity) {
  const CompileResult r = CompileFile(Src("scenarios/piston_assembly.yaml"));
  ASSERT_EQ(r.operations.size(), 2u);
  const OperationPlan& rod = r.operations[1];
  const PlannedMotion* shift = nullptr;
  for (const PlannedMotion& m : rod.motions)
    if (m.label.find("DROP-INTO/SHIFT") != std::string::npos) shift = &m;
  ASSERT_NE(shift, nullptr);
  EXPECT_TRUE(shift->contacts.empty());
  EXPECT_EQ(shift->guard_parameter, "emergency-stop");
  bool said = false;
  for (const std::string& line : shift->explain)
    said = said || line.find("to stay clear of PISTON/CAVITY") != std::string::npos;
  EXPECT_TRUE(said);
  // The midpoint of LEFT-OF (E past the axis) and the landing's CONTACT (the mouth within
  // r_pin + r_hole cos(tilt) of the face's center) would have been twice as far out or more.
  const double E = 0.022, w = 0.0805 + 0.081 * std::cos(0.1);
  EXPECT_LT(std::abs(shift->amount), 0.5 * (E + w) * 0.5);
  EXPECT_GE(std::abs(shift->amount), E);
}

// The hand's boxes are named in the hand's own axes, as the simulator names them: holding the
// plate turned 90 degrees, the fingers meet the jaws' front with their LEFT faces (predicted as
// their BACK before, from the box's faces in W, and never matched).
TEST(FeedbackPickPlaceTest, TheFingersFacesAreNamedInTheHandsAxes) {
  const CompileResult r = CompileFile(Src("tests/data/feedback/peg_in_plate.yaml"));
  std::set<std::string> fingers;
  for (const OperationPlan& op : r.operations) {
    for (const PlannedMotion& m : op.motions) {
      for (const PredictedContact& c : m.contacts) {
        if (c.moving.part == "HAND" && c.world.part == "VISE") fingers.insert(c.moving.ToString());
      }
    }
  }
  EXPECT_EQ(fingers, (std::set<std::string>{"HAND/FINGER+/LEFT", "HAND/FINGER-/LEFT"}));
}

// A part grasped for the hole the next INSERT puts a peg in is not held over the hole's mouths
// (IV.1.3). The plate of peg_in_plate.yaml without its two stops: its largest faces are the ones
// the hole goes through, and the fingers went there, over the hole (compile then failed at the
// approach: "the hand's swept volume meets PEG"). The insertion's path leaves those faces two
// strips above and below the hole, each smaller than the sides: the fingers take the sides.
TEST(FeedbackPickPlaceTest, TheGraspLeavesTheInsertionsPathFree) {
  const fs::path dir = fs::path(LAMA_BINARY_DIR) / "tmp" / "lama_feedback_free_plate";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string scene = ReadFile(Src("tests/data/feedback/peg_in_plate_scene.yaml"));
  const std::size_t from = scene.find("workcell:");
  const std::size_t to = scene.find("placements:");
  ASSERT_TRUE(from != std::string::npos && to != std::string::npos && from < to);
  scene.erase(from, to - from);
  const std::string up = "../../../";
  for (std::size_t at = scene.find(up); at != std::string::npos; at = scene.find(up))
    scene.replace(at, up.size(), Src(""));
  WriteFile((dir / "peg_in_plate_scene.yaml").string(), scene);
  std::string scenario = ReadFile(Src("tests/data/feedback/peg_in_plate.yaml"));
  const std::size_t robots = scenario.find(up);
  ASSERT_NE(robots, std::string::npos);
  scenario.replace(robots, up.size(), Src(""));
  const std::string path = (dir / "peg_in_plate.yaml").string();
  WriteFile(path, scenario);

  const CompileResult r = CompileFile(path);
  EXPECT_NE(r.program.find("LGSET on BODY (LEFT/RIGHT from TOP)"), std::string::npos)
      << r.program.substr(0, 3000);
  // (The piston of piston_assembly.yaml stays held across its pin-hole's axis at its center of
  // gravity: the pin's path takes only the angles about the pin's axis out of its legal range,
  // 1.728 to 1.118; the golden program shows it.)
}

// A push's end stop is met where the held part sits in the hand along the fit, which the landing
// (against the peg) does not measure: the plate, held by its sides with the hand turned 90
// degrees, is centered by the fingers across the fit only, and along it is where it was placed
// (0.02 in) give or take x's accuracy. Its push's range used to be x's accuracy alone, and on
// seeds 2 and 3 the run stopped at an ERROR "touched outside the predicted range" with the plate
// home on the peg.
TEST(FeedbackPickPlaceTest, APushsStopIsMetWhereTheHeldPartSitsInTheHand) {
  const CompileResult r = CompileFile(Src("tests/data/feedback/peg_in_plate.yaml"));
  const PlannedMotion& push = MotionEnding(r, "PUSH-INTO/PUSH");
  ASSERT_FALSE(push.contacts.empty());
  // Half the range: x accuracy 0.005 + the plate's placement 0.02 + x accuracy 0.005 (the hand
  // that picked it up), with the simulated spread.
  const double half = 0.005 + 0.025;
  for (const PredictedContact& c : push.contacts)
    EXPECT_GE(c.axis_range.Length(), 2 * half - 1e-9) << c.moving.ToString();
  EXPECT_NEAR(push.end, push.contacts.front().axis_range.hi + half, 1e-9);
  const fs::path out = fs::path(LAMA_BINARY_DIR) / "tmp" / "lama_plate_push_seed2";
  fs::remove_all(out);
  const testing::CliResult run = testing::RunLama(
      {"run", Src("tests/data/feedback/peg_in_plate.yaml"), "--seed", "2", "--out", out.string()});
  const nlohmann::json result = nlohmann::json::parse(ReadFile((out / "result.json").string()));
  EXPECT_TRUE(result["error"].is_null()) << result["error"].dump();
  EXPECT_TRUE(result["goal_met"].get<bool>()) << run.out;
}

// The rod's push ends with its bar's back on the piston's cavity wall, where the cavity's box
// face lies flush with its two cylinders' sides: the simulator reports a contact with each, so
// the three are predicted (before: only PISTON/BODY/BOTTOM, the face nearest the contact
// volume's centre, which a run touches only at the mouth's edge). The piston hangs on the pin and
// gives way, so each may begin anywhere up to the push's end.
TEST(FeedbackPickPlaceTest, TheRodsPushEndsOnTheCavityWall) {
  const CompileResult r = CompileFile(Src("scenarios/piston_assembly.yaml"));
  const PlannedMotion* push = nullptr;
  for (const OperationPlan& op : r.operations) {
    for (const PlannedMotion& m : op.motions)
      if (m.label == "INSERT/DO/PEG-IN-HOLE/INSERT/PUSH-INTO/PUSH") push = &m;
  }
  ASSERT_NE(push, nullptr);
  std::set<std::string> walls;
  for (const PredictedContact& c : push->contacts) {
    EXPECT_EQ(c.role, ContactRole::kDesired);
    EXPECT_DOUBLE_EQ(c.axis_range.hi, push->end);
    if (c.moving.ToString() == "PISTON-ROD/BAR/BACK") walls.insert(c.world.ToString());
  }
  // ... and the body's BOTTOM, which the wall ends at where the bar crosses the cavity's mouth.
  EXPECT_EQ(walls, (std::set<std::string>{"PISTON/CAVITY-BOX/FRONT", "PISTON/CAVITY-LEFT/SIDE",
                                          "PISTON/CAVITY-RIGHT/SIDE", "PISTON/BODY/BOTTOM"}));
  EXPECT_FALSE(push->must_contact);
}

}  // namespace
}  // namespace lama::feedback
