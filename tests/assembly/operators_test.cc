// The assembly operator file (docs/assembly.md): the shipped file reads, malformed files are
// refused at file:line:col.

#include <gtest/gtest.h>

#include <string>

#include "engine/common/error.h"
#include "planner/assembly/operators.h"

namespace lama::assembly {
namespace {

const std::string kShipped =
    std::string(LAMA_SOURCE_DIR) + "/scenarios/operators/assembly_operators.lisp";

TEST(OperatorsTest, ShippedFileHasTheThesisOperators) {
  const OperatorLibrary lib = LoadOperators(kShipped);
  for (const char* op : {"GRASP", "UNGRASP", "PLACE-IN-VISE", "REMOVE-FROM-VISE", "INSERT",
                         "PUSH-INTO", "PUSH-THROUGH"}) {
    EXPECT_NE(lib.Find(op), nullptr) << op;
  }
  const OperatorSpec& insert = lib.Get("INSERT");
  ASSERT_EQ(insert.options.size(), 2u);
  EXPECT_EQ(insert.options[0].name, "HOLD-PEG");
  EXPECT_EQ(insert.options[0].conditions[0].ToString(), "(HELD OBJ1)");
  EXPECT_EQ(insert.options[1].conditions[1].ToString(), "(CLAMPED OBJ1)");
  ASSERT_TRUE(insert.clearance.has_value());
  EXPECT_DOUBLE_EQ(insert.clearance->second, 0.02);
  ASSERT_EQ(insert.establishes.size(), 1u);
  EXPECT_TRUE(insert.establishes[0].free_along_axis);
  const OperatorSpec& push = lib.Get("PUSH-THROUGH");
  EXPECT_EQ(push.name, "PUSH-INTO");
  EXPECT_TRUE(push.options[0].conditions[0].roles[0].one_of);
}

// Expects ParseOperators(text) to throw an InputError whose message starts with where.
void ExpectRefused(const std::string& text, const std::string& where, const std::string& what) {
  try {
    ParseOperators(text, "ops.lisp");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(where, 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(OperatorsTest, MalformedFilesAreRefusedWithTheirLocation) {
  const std::string rest =
      "(OPERATOR GRASP (ARGUMENTS OBJ))\n(OPERATOR UNGRASP (ARGUMENTS OBJ))\n"
      "(OPERATOR PLACE-IN-VISE (ARGUMENTS OBJ))\n(OPERATOR REMOVE-FROM-VISE (ARGUMENTS OBJ))\n"
      "(OPERATOR PUSH-INTO (ARGUMENTS OBJ1 OBJ2))\n";
  // An unknown requirement.
  ExpectRefused(
      "(OPERATOR INSERT\n  (ARGUMENTS OBJ1 OBJ2)\n  (REQUIRES (LEVITATING OBJ2)))\n" + rest,
      "ops.lisp:3:14", "unknown requirement LEVITATING");
  // A role that is not an argument.
  ExpectRefused("(OPERATOR INSERT (ARGUMENTS OBJ1 OBJ2)\n  (OPTION A (HELD OBJ3)))\n" + rest,
                "ops.lisp:2:19", "OBJ3 is not an argument of INSERT");
  // Wrong arity.
  ExpectRefused("(OPERATOR INSERT (ARGUMENTS OBJ1 OBJ2) (REQUIRES (ALIGNABLE OBJ1)))\n" + rest,
                "ops.lisp:1:50", "ALIGNABLE takes 2 role(s)");
  // A bad number.
  ExpectRefused("(OPERATOR INSERT (ARGUMENTS OBJ1 OBJ2) (CLEARANCE 0.01 0.001))\n" + rest,
                "ops.lisp:1:56", "CLEARANCE max is below min");
  // Unbalanced parentheses (the reader's error).
  ExpectRefused("(OPERATOR INSERT (ARGUMENTS OBJ1 OBJ2)\n" + rest, "ops.lisp:1:1", "");
  // An operator defined twice.
  ExpectRefused(rest + "(OPERATOR INSERT (ARGUMENTS A B))\n(OPERATOR PUSH-INTO (ARGUMENTS A))\n",
                "ops.lisp:7:1", "defined twice");
  // The planner binds GRASP to one part.
  ExpectRefused("(OPERATOR INSERT (ARGUMENTS A B))\n(OPERATOR GRASP (ARGUMENTS A B))\n" +
                    rest.substr(rest.find('\n') + 1),
                "ops.lisp:2:1", "GRASP must take 1 argument(s), not 2");
  // An operator the planner needs is missing.
  ExpectRefused("(OPERATOR GRASP (ARGUMENTS OBJ))\n", "ops.lisp", "does not define UNGRASP");
}

TEST(OperatorsTest, MalformedFileOnDiskNamesTheFile) {
  const std::string bad = std::string(LAMA_SOURCE_DIR) + "/tests/data/assembly/bad_operators.lisp";
  try {
    LoadOperators(bad);
    ADD_FAILURE() << "accepted " << bad;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_operators.lisp:4:26"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lama::assembly
