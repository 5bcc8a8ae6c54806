#include "llama_runtime/reader/sexpr.h"

#include <gtest/gtest.h>

#include "engine/common/error.h"

namespace lama::sexpr {
namespace {

TEST(ReaderTest, AtomsListsAndLocations) {
  std::vector<Node> forms = ReadAll(
      "(change z by (inch -0.5) while (zforce < \"detect-contact\"))\n"
      "; comment\n"
      "  [ROD small-end] 90. .5 1e-3 +$ //$ 'x",
      "p.llama");
  ASSERT_EQ(forms.size(), 8u);
  const Node& change = forms[0];
  EXPECT_EQ(change.Head(), "CHANGE");
  EXPECT_EQ(change.loc.line, 1);
  EXPECT_EQ(change.loc.col, 1);
  EXPECT_EQ(change[1].text, "Z");
  EXPECT_EQ(change[1].spelling, "z");
  EXPECT_EQ(change[3][1].number, -0.5);
  EXPECT_EQ(change[3][1].loc.col, 20);
  EXPECT_TRUE(change[5][2].IsString());
  EXPECT_EQ(change[5][2].text, "detect-contact");
  EXPECT_TRUE(forms[1].bracket);
  EXPECT_EQ(forms[1].loc.line, 3);
  EXPECT_EQ(forms[1].loc.col, 3);
  EXPECT_EQ(forms[1][1].text, "SMALL-END");
  EXPECT_TRUE(forms[2].IsNumber());
  EXPECT_EQ(forms[2].number, 90.0);
  EXPECT_EQ(forms[3].number, 0.5);
  EXPECT_EQ(forms[4].number, 1e-3);
  EXPECT_TRUE(forms[5].IsSymbol("+$"));
  EXPECT_TRUE(forms[6].IsSymbol("//$"));
  EXPECT_EQ(forms[7].Head(), "QUOTE");
  EXPECT_EQ(forms[7].ToString(), "'X");
}

struct BadCase {
  const char* text;
  int line;
  int col;
  const char* fragment;
};

TEST(ReaderTest, PreciseErrors) {
  const BadCase cases[] = {
      {"(a (b c)", 1, 1, "unclosed '('"},
      {"(a b))", 1, 6, "unexpected ')'"},
      {"\n  \"abc", 2, 3, "unterminated string"},
      {"(a ]", 1, 4, "closes the '('"},
      {"'", 1, 1, "quote ' must be followed"},
      {"(a \"x\\q\")", 1, 7, "unknown escape"},
      {"(SETQ A 1e999)", 1, 9, "number 1e999 is out of range"},
      {"(SETQ A -1e400)", 1, 9, "out of range"},
      // A string that lost its closing quote pairs with the next string's opening one: the
      // quote left over is reported, and the string that ran over lines is named.
      {"(MOVE X TO 1 WHILE (XFORCE < \"stop))\n(ERROR \"blocked\" 1 \"in\")", 2, 23,
       "the string opened at 1:30 runs over 2 lines: is its closing quote missing?"},
  };
  for (const BadCase& c : cases) {
    try {
      ReadAll(c.text, "f.llama");
      ADD_FAILURE() << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().line, c.line) << c.text << ": " << e.what();
      EXPECT_EQ(e.where().col, c.col) << c.text << ": " << e.what();
      EXPECT_NE(e.message().find(c.fragment), std::string::npos) << e.what();
    }
  }
}

TEST(ReaderTest, DepthIsBounded) {
  std::string deep(100000, '(');
  EXPECT_THROW(ReadAll(deep, "deep"), InputError);
}

TEST(ReaderTest, PrintsBack) {
  const Node n = ReadOne("(a \"q\\\"x\" [b 1.5] 'c)", TextOrigin{"x", 1, 1, {}});
  EXPECT_EQ(n.ToString(), "(A \"q\\\"x\" [B 1.5] 'C)");
  EXPECT_EQ(ReadOne(n.ToString(), TextOrigin{"y", 1, 1, {}}).ToString(), n.ToString());
}

TEST(ReaderTest, OriginOffsetsForEmbeddedText) {
  TextOrigin origin{"s.yaml", 10, 5, {5, 7}};
  std::vector<Node> forms = ReadAll("(a)\n(b)", origin);
  EXPECT_EQ(forms[0].loc.line, 10);
  EXPECT_EQ(forms[0].loc.col, 5);
  EXPECT_EQ(forms[1].loc.line, 11);
  EXPECT_EQ(forms[1].loc.col, 7);
}

}  // namespace
}  // namespace lama::sexpr
