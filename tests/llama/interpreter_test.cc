// The LLAMA interpreter against a recording robot: what it sends, what the program sees, and
// that ground truth reaches only the trace.

#include "llama_runtime/interpreter.h"

#include <gtest/gtest.h>

#include "engine/model/loader.h"
#include "llama_runtime/checker.h"
#include "robots/kinematic_robot.h"

namespace lama::llama {
namespace {

std::size_t At(Axis a) { return static_cast<std::size_t>(a); }

const RobotModel& Model() {
  static const RobotModel robot = LoadRobot(LAMA_SOURCE_DIR "/robots/little_robot.yaml");
  return robot;
}

// A robot whose every motion ends by FORCE half-way, whose readings are fixed, and whose ground
// truth counts how often it is asked.
class RecordingRobot : public Robot, public GroundTruth {
 public:
  const RobotModel& model() const override { return Model(); }
  MotionResult Move(const MotionRequest& r) override {
    requests.push_back(r);
    MotionResult m;
    m.start = axes;
    for (const AxisGoal& g : r.goals) axes[At(g.axis)] += 0.5 * (g.target - axes[At(g.axis)]);
    m.end = axes;
    m.termination = Termination::kForce;
    m.forces = forces;
    return m;
  }
  AxisValues ReadAxes() const override { return axes; }
  ForceReading ReadForces() override { return forces; }
  double TimeSeconds() const override { return 0.0; }
  const GroundTruth* ground_truth() const override {
    ++truth_queries;
    return this;
  }
  std::vector<RigidTransform> PartPoses() const override { return {}; }
  std::vector<ObservedContact> LastMotionContacts() const override {
    ObservedContact c;
    c.a = "SECRET/A";
    c.b = "SECRET/B";
    return {c};
  }

  AxisValues axes{};
  ForceReading forces;
  std::vector<MotionRequest> requests;
  mutable int truth_queries = 0;
};

class CollectingSink : public TraceSink {
 public:
  void OnMotion(const MotionRecord& r) override { records.push_back(r); }
  std::vector<MotionRecord> records;
};

std::unique_ptr<Program> Compile(const std::string& text) {
  CheckResult r = ReadAndCheck(text, "p.llama", Model(), ParameterTable::FromRobot(Model()));
  EXPECT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors[0].ToString());
  return std::move(r.program);
}

TEST(InterpreterTest, GroundTruthGoesToTheTraceOnly) {
  RecordingRobot robot;
  robot.axes[At(Axis::kZ)] = 2.0;
  auto p = Compile("(CHANGE Z BY 0.2 WHILE (ZFORCE < 1)) (LIST (CONTACT?) (GETMF ZPOS))");
  RunResult untraced = RunProgram(*p, robot, ParameterTable::FromRobot(Model()), nullptr);
  EXPECT_EQ(untraced.status, RunResult::Status::kFinished);
  EXPECT_EQ(robot.truth_queries, 0);                // no trace: never asked
  EXPECT_EQ(untraced.value.ToString(), "(T 2.1)");  // what the controller reads
  CollectingSink sink;
  RunProgram(*p, robot, ParameterTable::FromRobot(Model()), &sink);
  ASSERT_EQ(sink.records.size(), 1u);
  EXPECT_TRUE(sink.records[0].has_ground_truth);
  ASSERT_EQ(sink.records[0].contacts.size(), 1u);
  EXPECT_EQ(sink.records[0].contacts[0].a, "SECRET/A");
  EXPECT_EQ(sink.records[0].source.line, 1);
  EXPECT_EQ(sink.records[0].statement, "(CHANGE Z BY 0.2 WHILE (ZFORCE < 1))");
}

TEST(InterpreterTest, RequestsAreInRobotAxisCoordinates) {
  RecordingRobot robot;
  robot.axes[At(Axis::kX)] = 2.48;
  robot.axes[At(Axis::kZ)] = 1.844;
  auto p = Compile(
      "(SETQ LOCAL-REF (REF (INCH (2.35 0 1.844)) (DEGREE (0 0 180)) TABLE))\n"
      "(CHANGE X BY 0.2 WHILE (XFORCE < \"detect-contact\"))\n");
  RunProgram(*p, robot, ParameterTable::FromRobot(Model()), nullptr);
  ASSERT_EQ(robot.requests.size(), 1u);
  const MotionRequest& r = robot.requests[0];
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_EQ(r.goals[0].axis, Axis::kX);
  EXPECT_NEAR(r.goals[0].target, 2.28, 1e-12);
  EXPECT_EQ(r.source.line, 2);
  ForceReading f;
  f.x = -0.6;  // pushing along T's -x, i.e. along local +x, harder than 0.5 N
  EXPECT_TRUE(r.stop_when->Evaluate(f, 0.0));
}

TEST(InterpreterTest, StatementBudgetStopsEndlessLoops) {
  RecordingRobot robot;
  auto p = Compile("(PROG () A (GO A))");
  RunOptions o;
  o.max_statements = 1000;
  const RunResult r = RunProgram(*p, robot, ParameterTable::FromRobot(Model()), nullptr, o);
  EXPECT_EQ(r.status, RunResult::Status::kFault);
  EXPECT_EQ(r.where.line, 1);
  EXPECT_NE(r.message.find("more than 1000 statements"), std::string::npos);
}

TEST(InterpreterTest, CountsStatements) {
  RecordingRobot robot;
  auto p = Compile("(PROG (I) (SETQ I 0) L (SETQ I (+ I 1)) (COND ((< I 10) (GO L))))");
  const RunResult r = RunProgram(*p, robot, ParameterTable::FromRobot(Model()), nullptr);
  EXPECT_EQ(r.status, RunResult::Status::kFinished);
  // PROG, the first SETQ, then per round SETQ, +, COND, <, and GO in 9 of the 10 rounds.
  EXPECT_EQ(r.statements, 1 + 1 + 10 * 4 + 9);
}

TEST(InterpreterTest, RecursionWorksWithinTheDepthLimit) {
  RecordingRobot robot;
  auto p = Compile("(DEFUN FACT (N) (COND ((< N 2) 1) (T (* N (FACT (- N 1)))))) (FACT 10)");
  const RunResult r = RunProgram(*p, robot, ParameterTable::FromRobot(Model()), nullptr);
  EXPECT_EQ(r.status, RunResult::Status::kFinished);
  EXPECT_EQ(r.value.ToString(), "3628800");
}

TEST(InterpreterTest, ErrorCarriesTheMessageAndTheFormsLocation) {
  RecordingRobot robot;
  auto p = Compile("(SETQ A 3)\n  (ERROR \"missed by\" A 'INCHES)");
  const RunResult r = RunProgram(*p, robot, ParameterTable::FromRobot(Model()), nullptr);
  EXPECT_EQ(r.status, RunResult::Status::kRaised);
  EXPECT_EQ(r.message, "missed by 3 INCHES");
  EXPECT_EQ(r.where.file, "p.llama");
  EXPECT_EQ(r.where.line, 2);
  EXPECT_EQ(r.where.col, 3);
}

TEST(InterpreterTest, RunsAgainstTheKinematicRobotDeterministically) {
  const Scenario scenario = LoadScenario(LAMA_SOURCE_DIR "/scenarios/rod_on_pin.yaml");
  auto p = Compile("(CHANGE X BY -0.2 WHILE (XFORCE > -0.5)) (GETMF XPOS)");
  KinematicOptions o;
  o.seed = 3;
  auto a = MakeKinematicRobot(scenario, o);
  auto b = MakeKinematicRobot(scenario, o);
  JsonLinesTrace ta(scenario.robot);
  JsonLinesTrace tb(scenario.robot);
  RunProgram(*p, *a, ParameterTable::FromRobot(Model()), &ta);
  RunProgram(*p, *b, ParameterTable::FromRobot(Model()), &tb);
  EXPECT_EQ(ta.text(), tb.text());
  EXPECT_EQ(ta.records(), 1);
}

}  // namespace
}  // namespace lama::llama
