#pragma once
// S-expression reader shared by LLAMA programs, the strategy language and the S-expressions
// embedded in scenario files (thesis Figs 1.7, 1.8, 5.3, 5.12).
//
// Syntax: lists in ( ) or [ ] (brackets are the thesis's object references, e.g. [ROD SMALL-END];
// they read as lists marked `bracket`), numbers (`3`, `-0.5`, `.5`, `90.`, `1e-3`), strings in
// double quotes with \" and \\ escapes, symbols (anything else; compared case-insensitively and
// stored upper-cased, with the original spelling kept), `'x` for (QUOTE x), and `;` comments to the
// end of the line. Every node keeps the file:line:col where it starts.
//
// The reader knows nothing of LLAMA: it never evaluates and never exits; bad text raises
// lama::InputError with the location of the fault ("unclosed '(' opened here", ...).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/source_location.h"

namespace lama::sexpr {

enum class Kind { kList, kSymbol, kNumber, kString };

struct Node {
  Kind kind = Kind::kList;
  std::string text;      // symbol: upper-cased name; string: the decoded contents; number: spelling
  std::string spelling;  // the text as written (symbols and numbers)
  double number = 0.0;   // kNumber only
  bool bracket = false;  // kList written with [ ]
  std::vector<Node> items;  // kList only
  SourceLocation loc;

  bool IsList() const { return kind == Kind::kList; }
  bool IsSymbol() const { return kind == Kind::kSymbol; }
  bool IsSymbol(std::string_view upper_name) const {
    return kind == Kind::kSymbol && text == upper_name;
  }
  bool IsNumber() const { return kind == Kind::kNumber; }
  bool IsString() const { return kind == Kind::kString; }
  // The head symbol of a list, upper-cased ("" when not a list starting with a symbol).
  std::string_view Head() const;
  std::size_t size() const { return items.size(); }
  const Node& operator[](std::size_t i) const { return items[i]; }

  // Prints the node back as text (symbols upper-cased, strings quoted).
  std::string ToString() const;
};

// Where the text starts in its file, so that text embedded in another file (a YAML string) reports
// the outer file's positions. `line_starts[i]`, when given, is the column in the outer file of the
// first character of line i of the text (block scalars strip indentation).
struct TextOrigin {
  std::string file;
  int first_line = 1;
  int first_col = 1;
  std::vector<int> line_start_cols;  // optional per-line starting columns (1-based)
};

struct ReadLimits {
  std::size_t max_depth = 512;         // nested lists
  std::size_t max_nodes = 10'000'000;  // total nodes
};

// Reads every top-level form of `text`. Throws lama::InputError on malformed text.
std::vector<Node> ReadAll(std::string_view text, const TextOrigin& origin,
                          const ReadLimits& limits = {});
std::vector<Node> ReadAll(std::string_view text, const std::string& file);

// Reads exactly one form (whitespace and comments around it allowed).
Node ReadOne(std::string_view text, const TextOrigin& origin, const ReadLimits& limits = {});

// Builders for tests and generated code.
Node Symbol(std::string_view name);
Node Number(double value);
Node String(std::string_view value);
Node List(std::vector<Node> items);

}  // namespace lama::sexpr
