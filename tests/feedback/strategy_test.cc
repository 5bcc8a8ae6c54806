#include "planner/feedback/strategy.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/common/error.h"

namespace lama {
namespace {

std::string LibraryDir() { return std::string(LAMA_SOURCE_DIR) + "/scenarios/strategies"; }

TEST(StrategyLibraryTest, ShipsTheThesisStrategies) {
  const StrategyLibrary lib = StrategyLibrary::LoadDirectory(LibraryDir());
  for (const char* name :
       {"PEG-IN-HOLE", "DROP-INTO", "MATE", "PUSH-INTO", "INSERT", "WIGGLE-INTO", "PROBE-SEARCH",
        "SLIDE-SEARCH", "GRASP-AND-RECENTER", "TAP-TO-LOCALIZE"}) {
    EXPECT_NE(lib.Find(name), nullptr) << name;
  }
  const Strategy* drop = lib.Find("DROP-INTO");
  ASSERT_NE(drop, nullptr);
  ASSERT_EQ(drop->steps.size(), 3u);
  EXPECT_EQ(drop->steps[0].name, "ROTATE");
  ASSERT_TRUE(drop->steps[0].motions[0].amount.has_value());
  EXPECT_EQ(drop->steps[0].motions[0].axis, Axis::kRZ);  // R is the rotation about the reference z
  EXPECT_FALSE(drop->steps[1].motions[0].amount.has_value());  // SHIFT's distance: the planner's
  EXPECT_EQ(drop->steps[2].such_that->Head(), "CONTACT");
  const Strategy* mate = lib.Find("MATE");
  EXPECT_EQ(mate->steps.back().motions[0].guard, ForceGuard::kWith);
  const Strategy* peg = lib.Find("PEG-IN-HOLE");
  EXPECT_EQ(peg->args[0].type, "CYL");
  EXPECT_EQ(peg->args[1].type, "CYL-HOLE");
  EXPECT_EQ(peg->reference->Head(), "ALIGNED&CENTERED");
}

TEST(StrategyLibraryTest, ExpandsCallsAsMacros) {
  const StrategyLibrary lib = StrategyLibrary::LoadDirectory(LibraryDir());
  const std::vector<sexpr::Node> args = sexpr::ReadAll("[PISTON-PIN] [ROD SMALL-END-HOLE]", "args");
  std::vector<ExpandedStep> steps = lib.Expand("PEG-IN-HOLE", args);
  // DROP-INTO (3 motions) + MATE (5 motions, 2 SETQs) + PUSH-INTO (1 motion).
  ASSERT_EQ(steps.size(), 11u);
  EXPECT_EQ(steps[0].Label(), "PEG-IN-HOLE/DROP/DROP-INTO/ROTATE");
  EXPECT_EQ(steps[2].Label(), "PEG-IN-HOLE/DROP/DROP-INTO/LANDING");
  EXPECT_EQ(steps[4].step->kind, StrategyStep::Kind::kSetq);
  EXPECT_EQ(steps.back().Label(), "PEG-IN-HOLE/INSERT/PUSH-INTO/PUSH");
  // The innermost arguments are bound to the outermost call's objects.
  EXPECT_EQ(steps[2].bindings.at("PEG").ToString(), "[PISTON-PIN]");
  EXPECT_EQ(steps[2].bindings.at("HOLE").ToString(), "[ROD SMALL-END-HOLE]");
  // INSERT wraps PEG-IN-HOLE.
  EXPECT_EQ(lib.Expand("INSERT", args).size(), 11u);
}

TEST(StrategyLibraryTest, AUserAddsAStrategyByWritingAFile) {
  const std::filesystem::path dir =
      std::filesystem::path(LAMA_BINARY_DIR) / "tmp" / "lama_strategy_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const auto& e : std::filesystem::directory_iterator(LibraryDir())) {
    std::filesystem::copy_file(e.path(), dir / e.path().filename());
  }
  std::ofstream(dir / "mine.lisp") << R"((STRATEGY TWO-STAGE-INSERT (PEG HOLE)
  (TYPE (PEG CYL) (HOLE CYL-HOLE))
  (FIRST : (DROP-INTO PEG HOLE) SUCH-THAT (PARTLY (FITS-IN PEG HOLE)))
  (THEN : (PUSH-INTO PEG HOLE) SUCH-THAT (FITS-IN PEG HOLE))))";
  const StrategyLibrary lib = StrategyLibrary::LoadDirectory(dir.string());
  ASSERT_NE(lib.Find("TWO-STAGE-INSERT"), nullptr);
  EXPECT_EQ(lib.Expand("TWO-STAGE-INSERT", sexpr::ReadAll("[A] [B]", "x")).size(), 4u);
  std::filesystem::remove_all(dir);
}

// A directory without strategy files is refused naming it (the compile would otherwise fail
// later with "unknown strategy INSERT", located nowhere).
TEST(StrategyLibraryTest, ADirectoryWithoutStrategiesIsRefused) {
  const std::filesystem::path dir =
      std::filesystem::path(LAMA_BINARY_DIR) / "tmp" / "lama_strategy_empty";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  try {
    StrategyLibrary::LoadDirectory(dir.string());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, dir.string());
    EXPECT_NE(e.message().find("holds no .lisp file"), std::string::npos) << e.what();
  }
}

struct Bad {
  const char* text;
  int line, col;
  const char* fragment;
};

TEST(StrategyLibraryTest, MalformedStrategiesAreRefusedWithLocations) {
  const Bad cases[] = {
      {"(STRATEGY S (A)\n  (GO : (CHANGE W BY 1)))", 2, 17, "unknown axis W"},
      {"(STRATEGY S (A)\n  (GO : (CHANGE X) SUCH-THAT (TOUCHES A A)))", 2, 31,
       "unknown constraint TOUCHES"},
      {"(STRATEGY S (A)\n  (GO : (CHANGE X) SUCH-THAT (CONTACT A B)))", 2, 41, "unknown name B"},
      {"(STRATEGY S (A)\n  (GO (CHANGE X)))", 2, 3, "expected a step"},
      {"(STRATEGY S (A)\n  (TYPE (A SPHERE))\n  (GO : (CHANGE X)))", 2, 12, "unknown type SPHERE"},
      {"(STRATEGY S (A)\n  (GO : (CHANGE X BY)))", 2, 19, "BY needs a value"},
      {"(STRATEGY S (A)\n  (GO : (CHANGE X) SUCH-THAT))", 2, 20, "SUCH-THAT needs a constraint"},
      {"(STRATEGY S (A))", 1, 1, "has no steps"},
      {"(STRATEGY S (A)\n  (GO : (CHANGE X))\n  (GO : (CHANGE Y)))", 3, 4,
       "step GO is given twice"},
      {"(STRATEGY S (A)\n  (GO : (NOWHERE A)))", 2, 3, "calls NOWHERE"},
      {"(STRATEGY S (A)\n  (GO : (T2 A)))\n(STRATEGY T2 (B)\n  (GO : (S B)))", 4, 3,
       "recursive strategy call"},
      {"(STRATEGY S (A)\n  (GO : (DROP2 A A A)))\n(STRATEGY DROP2 (P H) (X : (CHANGE X)))", 2, 3,
       "takes 2 arguments, given 3"},
  };
  for (const Bad& b : cases) {
    try {
      StrategyLibrary lib;
      lib.AddText(b.text, "s.lisp");
      lib.Validate();
      ADD_FAILURE() << "accepted: " << b.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, "s.lisp");
      EXPECT_EQ(e.where().line, b.line) << b.text << "\n" << e.what();
      EXPECT_EQ(e.where().col, b.col) << b.text << "\n" << e.what();
      EXPECT_NE(e.message().find(b.fragment), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace lama
