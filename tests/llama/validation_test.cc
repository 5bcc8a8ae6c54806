// Predictions files and their validation against trace records (issue #9).

#include "llama_runtime/validation.h"

#include <gtest/gtest.h>

#include "engine/common/error.h"

namespace lama {
namespace {

llama::MotionRecord Record(int index, int line, Termination t,
                           std::vector<ObservedContact> contacts) {
  llama::MotionRecord r;
  r.index = index;
  r.source = SourceLocation{"p.llama", line, 1};
  r.result.termination = t;
  r.has_ground_truth = true;
  r.contacts = std::move(contacts);
  return r;
}

ObservedContact Seen(const std::string& a, const std::string& b, double x) {
  ObservedContact c;
  c.a = a;
  c.b = b;
  c.axes_at_first[static_cast<std::size_t>(Axis::kX)] = x;
  c.readings_at_first = c.axes_at_first;
  return c;
}

Predictions Landing() {
  return PredictionsFromJsonText(R"({"program": "p.llama", "motions": [
      {"line": 2, "col": 1, "expected": ["FORCE"], "contacts": [
        {"a": "ROD/END/*", "b": "PIN/PIN/TOP", "axis": "X", "min": 1.0, "max": 1.1,
         "desired": true}]}]})",
                                 "p.json");
}

// A predictions file whose one motion (at line 9) has the field `bad` ("NAME": VALUE) is refused
// with an error naming `where`.
void ExpectBadField(const std::string& bad, const std::string& where) {
  try {
    PredictionsFromJsonText(R"({"program": "p", "motions": [{"line": 9, "col": 1,
        "expected": [], "contacts": [], )" +
                                bad + "}]}",
                            "e.json");
    ADD_FAILURE() << bad;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
  }
}

TEST(FeatureMatchTest, WildcardsCoverOneLevelEach) {
  EXPECT_TRUE(FeatureMatches("ROD/END/BOTTOM", "ROD/END/BOTTOM"));
  EXPECT_TRUE(FeatureMatches("ROD/END/*", "ROD/END/BOTTOM"));
  EXPECT_TRUE(FeatureMatches("ROD/*/*", "ROD/BAR/LEFT"));
  EXPECT_FALSE(FeatureMatches("ROD/END/*", "ROD/BAR/LEFT"));
  EXPECT_FALSE(FeatureMatches("ROD/END", "ROD/END/BOTTOM"));
  EXPECT_FALSE(FeatureMatches("ROD/END/BOTTOM/X", "ROD/END/BOTTOM"));
  EXPECT_TRUE(FeatureMatches("TABLE/TOP", "TABLE/TOP"));
}

TEST(ValidationTest, AContactInItsRangeMatchesInEitherOrder) {
  const ValidationReport r = Validate(
      Landing(), {Record(1, 2, Termination::kForce, {Seen("PIN/PIN/TOP", "ROD/END/BOTTOM", 1.05)})},
      0.0);
  EXPECT_EQ(r.matched, 1);
  EXPECT_EQ(r.unexpected, 0);
  EXPECT_EQ(r.missed, 0);
  EXPECT_TRUE(r.passed());
}

// The predicted ranges are in the axes as the program reads them; the true axes differ by the
// positioning error. A contact the controller read inside the range matches wherever the carriage
// truly was, and one it read outside does not.
TEST(ValidationTest, ContactsAreJudgedByTheReadingsNotTheTrueAxes) {
  ObservedContact read_in = Seen("PIN/PIN/TOP", "ROD/END/BOTTOM", 1.05);
  read_in.axes_at_first[static_cast<std::size_t>(Axis::kX)] = 1.2;  // 0.15 in of error
  EXPECT_EQ(Validate(Landing(), {Record(1, 2, Termination::kForce, {read_in})}, 0.0).matched, 1);
  ObservedContact read_out = Seen("PIN/PIN/TOP", "ROD/END/BOTTOM", 1.05);
  read_out.readings_at_first[static_cast<std::size_t>(Axis::kX)] = 1.2;
  const ValidationReport r =
      Validate(Landing(), {Record(1, 2, Termination::kForce, {read_out})}, 0.0);
  EXPECT_EQ(r.matched, 0);
  EXPECT_EQ(r.missed, 1);
}

TEST(ValidationTest, OutOfRangeIsUnexpectedAndTheDesiredOneMissed) {
  const ValidationReport r = Validate(
      Landing(), {Record(1, 2, Termination::kForce, {Seen("ROD/END/BOTTOM", "PIN/PIN/TOP", 1.2)})},
      0.05);
  EXPECT_EQ(r.matched, 0);
  EXPECT_EQ(r.unexpected, 1);
  EXPECT_EQ(r.missed, 1);
  EXPECT_FALSE(r.passed());
  // Within the tolerance it matches.
  EXPECT_EQ(
      Validate(Landing(),
               {Record(1, 2, Termination::kForce, {Seen("ROD/END/BOTTOM", "PIN/PIN/TOP", 1.12)})},
               0.05)
          .matched,
      1);
}

TEST(ValidationTest, WrongTerminationFailsAndUnpredictedMotionsOnlyList) {
  const ValidationReport r =
      Validate(Landing(),
               {Record(1, 2, Termination::kPosition, {Seen("ROD/END/BOTTOM", "PIN/PIN/TOP", 1.05)}),
                Record(2, 7, Termination::kPosition, {Seen("ROD/BAR/LEFT", "TABLE/TOP", 0.0)})},
               0.0);
  ASSERT_EQ(r.motions.size(), 2u);
  EXPECT_FALSE(r.motions[0].termination_ok);
  EXPECT_FALSE(r.motions[1].predicted);
  EXPECT_TRUE(r.motions[1].termination_ok);
  EXPECT_EQ(r.unexpected, 1);
  EXPECT_FALSE(r.passed());
}

TEST(ValidationTest, AStatementRepeatedInStepsIsJudgedByItsLastExecution) {
  // A PROG loop makes the landing in steps: the earlier steps end by POSITION without the contact.
  const ValidationReport r =
      Validate(Landing(),
               {Record(1, 2, Termination::kPosition, {}), Record(2, 2, Termination::kPosition, {}),
                Record(3, 2, Termination::kForce, {Seen("ROD/END/BOTTOM", "PIN/PIN/TOP", 1.05)})},
               0.0);
  EXPECT_EQ(r.missed, 0);
  EXPECT_EQ(r.matched, 1);
  EXPECT_TRUE(r.passed());
  // The last execution still has to make it.
  const ValidationReport last = Validate(
      Landing(),
      {Record(1, 2, Termination::kPosition, {}), Record(2, 2, Termination::kPosition, {})}, 0.0);
  EXPECT_EQ(last.missed, 1);
  EXPECT_FALSE(last.passed());
}

TEST(ValidationTest, OneOfTwoAmbiguousDesiredContactsIsEnough) {
  // The push ends on either vise jaw (Fig 5.13: the readings cannot tell which).
  const Predictions p = PredictionsFromJsonText(R"({"program": "p.llama", "motions": [
      {"line": 2, "col": 1, "expected": ["FORCE"], "contacts": [
        {"a": "ROD/BAR/BACK", "b": "VISE/JAW+/*", "axis": "X", "min": 1.0, "max": 1.1,
         "desired": true, "ambiguous": true},
        {"a": "ROD/BAR/BACK", "b": "VISE/JAW-/*", "axis": "X", "min": 1.0, "max": 1.1,
         "desired": true, "ambiguous": true}]}]})",
                                                "p.json");
  const ValidationReport r = Validate(
      p, {Record(1, 2, Termination::kForce, {Seen("ROD/BAR/BACK", "VISE/JAW-/FRONT", 1.05)})}, 0.0);
  EXPECT_EQ(r.matched, 1);
  EXPECT_EQ(r.missed, 0);
  EXPECT_TRUE(r.passed());
  EXPECT_EQ(Validate(p, {Record(1, 2, Termination::kForce, {})}, 0.0).missed, 2);
}

// Parts fitted together, the hand and what it holds: their contacts anywhere are expected.
TEST(ValidationTest, ContactsBetweenStandingPairsAreNeitherMatchedNorUnexpected) {
  const Predictions p = PredictionsFromJsonText(R"({"program": "p.llama", "motions": [
      {"line": 2, "col": 1, "expected": ["FORCE"], "standing": [["PIN", "PISTON"]],
       "contacts": [{"a": "ROD/END/*", "b": "PIN/PIN/TOP", "axis": "X", "min": 1.0,
                     "max": 1.1, "desired": true}]}]})",
                                                "p.json");
  const ValidationReport r =
      Validate(p,
               {Record(1, 2, Termination::kForce,
                       {Seen("PIN/PIN/TOP", "ROD/END/BOTTOM", 1.05),    // matched
                        Seen("PISTON/BODY/SIDE", "PIN/PIN/SIDE", 0.3),  // standing, either order
                        Seen("PIN/PIN/SIDE", "PISTON/PIN-HOLE/SIDE", 2.0),
                        Seen("ROD/BAR/BACK", "PISTON/CAVITY/FRONT", 1.05)})},  // unexpected
               0.0);
  EXPECT_EQ(r.matched, 1);
  EXPECT_EQ(r.standing, 2);
  EXPECT_EQ(r.unexpected, 1);
  EXPECT_EQ(r.observed, 4);
  ASSERT_EQ(r.motions[0].unexpected.size(), 1u);
  EXPECT_EQ(r.motions[0].unexpected[0].a, "ROD/BAR/BACK");
  EXPECT_TRUE(r.passed());
  // A standing pair does not stand for a desired contact: the landing not seen is missed.
  const ValidationReport q = Validate(
      p, {Record(1, 2, Termination::kForce, {Seen("PISTON/BODY/SIDE", "PIN/PIN/TOP", 1.05)})}, 0.0);
  EXPECT_EQ(q.standing, 1);
  EXPECT_EQ(q.missed, 1);
  EXPECT_FALSE(q.passed());
  // Without the pair the same contact is unexpected.
  const ValidationReport u = Validate(
      Landing(), {Record(1, 2, Termination::kForce, {Seen("PISTON/BODY/SIDE", "PIN/PIN/SIDE", 1)})},
      0.0);
  EXPECT_EQ(u.unexpected, 1);
  EXPECT_EQ(u.standing, 0);
}

// The motions of a prelude (MATE's back-off before an edge scan) are not predicted themselves,
// but the pairs standing through their motion stand through them too; other contacts there are
// unexpected, and a motion outside every prelude has no standing pairs.
TEST(ValidationTest, APreludeTakesTheStandingPairsOfItsMotion) {
  const Predictions p = PredictionsFromJsonText(R"({"program": "p.llama", "motions": [
      {"line": 9, "col": 1, "expected": ["FORCE"], "standing": [["PIN", "PISTON"]],
       "prelude_lines": [5, 8], "contacts": []}]})",
                                                "p.json");
  const ValidationReport r =
      Validate(p,
               {Record(1, 7, Termination::kPosition,
                       {Seen("PISTON/BODY/SIDE", "PIN/PIN/TOP", 0.3),  // standing
                        Seen("ROD/BAR/BACK", "PISTON/CAVITY/FRONT", 0.3)}),
                Record(2, 4, Termination::kPosition, {Seen("PISTON/BODY/SIDE", "PIN/PIN/TOP", 0)})},
               0.0);
  ASSERT_EQ(r.motions.size(), 2u);
  EXPECT_FALSE(r.motions[0].predicted);
  EXPECT_EQ(r.motions[0].prelude_of_line, 9);
  EXPECT_EQ(r.motions[1].prelude_of_line, 0);
  EXPECT_EQ(r.motions[0].standing.size(), 1u);
  ASSERT_EQ(r.motions[0].unexpected.size(), 1u);
  EXPECT_EQ(r.motions[0].unexpected[0].a, "ROD/BAR/BACK");
  EXPECT_EQ(r.motions[1].unexpected.size(), 1u);  // line 4: before the prelude
  EXPECT_EQ(PredictionsFromJsonText(PredictionsToJsonText(p), "q.json").motions[0].prelude_last, 8);
  for (const char* bad : {R"("prelude_lines": [5])", R"("prelude_lines": [6, 5])",
                          R"("prelude_lines": [5, 9])", R"("prelude_lines": "5")"})
    ExpectBadField(bad, "motions[0].prelude_lines");
}

TEST(PredictionsTest, StandingPairsRoundTripAndBadOnesAreLocated) {
  const Predictions p = PredictionsFromJsonText(R"({"program": "p.llama", "motions": [
      {"line": 2, "col": 1, "expected": [], "contacts": [],
       "standing": [["HAND", "PISTON"], ["PIN", "PISTON"]]}]})",
                                                "p.json");
  const Predictions q = PredictionsFromJsonText(PredictionsToJsonText(p), "q.json");
  ASSERT_EQ(q.motions.size(), 1u);
  ASSERT_EQ(q.motions[0].standing.size(), 2u);
  EXPECT_EQ(q.motions[0].standing[1].first, "PIN");
  EXPECT_TRUE(q.motions[0].Standing("HAND/FINGER+/BACK", "PISTON/BODY/SIDE"));
  EXPECT_FALSE(q.motions[0].Standing("HAND/FINGER+/BACK", "PIN/PIN/SIDE"));
  for (const char* bad :
       {R"("standing": [["HAND"]])", R"("standing": [["HAND", 3]])", R"("standing": "HAND")"})
    ExpectBadField(bad, "motions[0].standing");
}

TEST(PredictionsTest, RoundTripAndLocatedErrors) {
  const Predictions p = Landing();
  const Predictions q = PredictionsFromJsonText(PredictionsToJsonText(p), "q.json");
  ASSERT_EQ(q.motions.size(), 1u);
  EXPECT_EQ(q.motions[0].contacts[0].a, "ROD/END/*");
  EXPECT_DOUBLE_EQ(q.motions[0].contacts[0].max, 1.1);
  EXPECT_TRUE(q.motions[0].contacts[0].desired);
  try {
    PredictionsFromJsonText("{\"program\": \"p\",\n  \"motions\": 3}", "e.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("motions: expected an array"), std::string::npos)
        << e.what();
  }
  try {
    PredictionsFromJsonText("{\n  \"program\": }", "e.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("e.json:2:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(PredictionsFromJsonText(R"({"program": "p", "motions": [{"line": 1, "col": 1,
      "expected": ["SOON"], "contacts": []}]})",
                                       "e.json"),
               InputError);
}

}  // namespace
}  // namespace lama
