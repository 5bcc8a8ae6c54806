#pragma once
// A position in a user's file: 1-based line and column. An empty file name means "no file" (text
// given on the command line, say); line 0 means "the whole file".

#include <string>

namespace lama {

struct SourceLocation {
  std::string file;  // as the user named it
  int line = 0;      // 1-based; 0 when unknown
  int col = 0;       // 1-based; 0 when unknown

  // "file:line:col", "file:line" or "file" depending on what is known.
  std::string ToString() const;
  bool operator==(const SourceLocation&) const = default;
};

}  // namespace lama
