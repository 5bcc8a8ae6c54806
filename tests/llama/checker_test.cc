// The LLAMA checker on forms built in code (as the feedback planner will hand them over) and on
// the cases the golden table cannot set up.

#include "llama_runtime/checker.h"

#include <gtest/gtest.h>

#include "engine/model/loader.h"

namespace lama::llama {
namespace {

using sexpr::List;
using sexpr::Number;
using sexpr::String;
using sexpr::Symbol;

const RobotModel& Robot() {
  static const RobotModel robot = LoadRobot(LAMA_SOURCE_DIR "/robots/little_robot.yaml");
  return robot;
}

CheckResult CheckText(const std::string& text, const ParameterTable& params) {
  return ReadAndCheck(text, "t.llama", Robot(), params);
}

CheckResult CheckText(const std::string& text) {
  return CheckText(text, ParameterTable::FromRobot(Robot()));
}

TEST(CheckerTest, AcceptsGeneratedForms) {
  // (CHANGE X BY "x" WHILE (XFORCE < "detect-contact")) built with the reader's builders, as the
  // code generator (V.3.2) produces it; locations are empty but the program checks.
  ParameterTable params = ParameterTable::FromRobot(Robot());
  params.Set("x", 0.1, "planner");
  std::vector<sexpr::Node> forms;
  forms.push_back(List({Symbol("CHANGE"), Symbol("X"), Symbol("BY"), String("x"), Symbol("WHILE"),
                        List({Symbol("XFORCE"), Symbol("<"), String("detect-contact")})}));
  forms.push_back(List({Symbol("COND"),
                        List({List({Symbol("CONTACT?"), Symbol("X"), Number(0.0), String("x")})}),
                        List({Symbol("T"), List({Symbol("ERROR")})})}));
  CheckResult r = Check(std::move(forms), "generated", Robot(), params);
  ASSERT_TRUE(r.ok()) << r.errors[0].ToString();
  EXPECT_EQ(r.program->motion_statements, 1);
  EXPECT_EQ(r.program->toplevel.args.size(), 2u);
}

TEST(CheckerTest, ParametersAreFoldedToTheirValues) {
  ParameterTable params = ParameterTable::FromRobot(Robot());
  params.Set("Shift", 0.02, "--param");  // names are case-insensitive
  CheckResult r = CheckText("(+ \"SHIFT\" \"shift\")", params);
  ASSERT_TRUE(r.ok());
  const Expr& e = r.program->toplevel.args[0];
  ASSERT_EQ(e.op, Op::kConst);
  EXPECT_DOUBLE_EQ(e.constant.number, 0.04);
}

TEST(CheckerTest, EqualNeedsTheToleranceParameter) {
  ParameterTable none;
  none.Set("detect-contact", 0.5, "test");
  CheckResult r = CheckText("(CHANGE X BY 0.1 WHILE (XFORCE = 0))", none);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].where.line, 1);
  EXPECT_EQ(r.errors[0].where.col, 32);
  EXPECT_NE(r.errors[0].message.find("force-tolerance"), std::string::npos);
  r = CheckText("(CHANGE R BY 0.1 WHILE (RFORCE = 0))", none);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].message.find("torque-tolerance"), std::string::npos);
  EXPECT_TRUE(CheckText("(CHANGE X BY 0.1 WHILE (XFORCE < 0))", none).ok());
}

TEST(CheckerTest, ErrorsAreSortedAndBounded) {
  std::string text;
  for (int i = 0; i < 40; ++i) text += "(NO-SUCH-FUNCTION)\n";
  CheckResult r = CheckText(text);
  EXPECT_EQ(r.errors.size(), kMaxDiagnostics);
  for (std::size_t i = 1; i < r.errors.size(); ++i) {
    EXPECT_LT(r.errors[i - 1].where.line, r.errors[i].where.line);
  }
  EXPECT_EQ(r.program, nullptr);
}

TEST(CheckerTest, UnknownLocalRefLeavesRotationsToTheRun) {
  // LOCAL-REF comes from a variable: RX might be the hand's rotation (local x along T's z), so
  // the checker must not refuse it; the interpreter checks it when the motion runs.
  CheckResult r = CheckText(
      "(SETQ F (REF (INCH (0 0 0)) (DEGREE (0 -90 0)) TABLE))\n"
      "(SETQ LOCAL-REF F)\n"
      "(CHANGE RX BY 0.1)\n");
  EXPECT_TRUE(r.ok()) << r.errors[0].ToString();
  // With LOCAL-REF known to be TABLE everywhere, it is refused.
  r = CheckText("(CHANGE RX BY 0.1)");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].message.find("cannot rotate the hand"), std::string::npos);
  // ATTACH can move any reff, so a constant LOCAL-REF is not trusted after one.
  r = CheckText(
      "(SETQ LOCAL-REF (REF (INCH (0 0 0)) (DEGREE (0 0 0)) TABLE))\n"
      "(ATTACH LOCAL-REF ARM)\n"
      "(MOVE X TO 9)\n");
  EXPECT_TRUE(r.ok());
}

TEST(CheckerTest, TravelIsCheckedInTheOnlyPossibleFrame) {
  // A single constant LOCAL-REF bound in a LET (TABLE is still possible outside it, so the
  // MOVE's absolute target is only checked at run time).
  CheckResult r =
      CheckText("(LET ((LOCAL-REF (REF (INCH (4 0 0)) (DEGREE (0 0 0)) TABLE))) (MOVE X TO 2))");
  EXPECT_TRUE(r.ok());
  r = CheckText("(MOVE X TO 5.5)");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors[0].where.col, 1);
  EXPECT_TRUE(CheckText("(MOVE X TO 5)").ok());  // the end of the travel is allowed
}

TEST(CheckerTest, StringsAreParametersExceptErrorMessages) {
  EXPECT_TRUE(CheckText("(ERROR \"any text at all\")").ok());
  EXPECT_FALSE(CheckText("(SETQ A \"any text at all\")").ok());
  EXPECT_TRUE(CheckText("(SETQ A '\"quoted data\")").ok());
}

TEST(CheckerTest, SuggestionsForNearNames) {
  CheckResult r = CheckText("(GETMF ZPOS) (CONTCAT? X 0 1)");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].message.find("did you mean CONTACT?"), std::string::npos);
  r = CheckText("(XFORCE)");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].message.find("force tests are written"), std::string::npos);
}

TEST(CheckerTest, ReadFileErrorsAreLocatedAtTheFile) {
  const CheckResult r =
      ReadAndCheckFile("/no/such/program.llama", Robot(), ParameterTable::FromRobot(Robot()));
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].where.file, "/no/such/program.llama");
  EXPECT_EQ(r.errors[0].message, "no such file");
}

// An empty program, or one of comments only, is refused: it is almost surely the wrong file, and
// a run of it would "finish" having done nothing.
TEST(CheckerTest, AProgramWithoutFormsIsRefused) {
  for (const char* text : {"", "  \n", "; only a comment\n"}) {
    const CheckResult r =
        ReadAndCheck(text, "empty.llama", Robot(), ParameterTable::FromRobot(Robot()));
    ASSERT_EQ(r.errors.size(), 1u) << text;
    EXPECT_EQ(r.errors[0].where.line, 1);
    EXPECT_NE(r.errors[0].message.find("the program has no forms"), std::string::npos);
    EXPECT_FALSE(r.program);
  }
}

}  // namespace
}  // namespace lama::llama
