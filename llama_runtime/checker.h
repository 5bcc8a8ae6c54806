#pragma once
// The LLAMA checker: everything that can be known before anything moves (issue #4).
//
// It compiles the reader's forms into a Program (program.h) and reports, each at its file:line:col:
//   - unknown functions (with a suggestion) and unknown variables;
//   - wrong arity and malformed special forms (SETQ, COND, LET, PROG, GO, DEFUN, ...);
//   - bad types where the checker knows them (a reff added to a number, a number as a base reff);
//   - unknown axes, force channels and force-test operators; WITH options that cannot be servoed
//     (Appendix 1, V.1.3; docs/llama.md);
//   - rotations the Little Robot does not have (Appendix 1: "only rotations of the hand about its
//     z axis and of the vise around the table's y axis are possible"), wherever LOCAL-REF is known
//     statically;
//   - a position outside an axis's travel when the position and LOCAL-REF are constants;
//   - unknown parameter names (string literals are looked up in the parameter table).
// What depends on run-time values is checked again by the interpreter.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/source_location.h"
#include "engine/model/robot_model.h"
#include "llama_runtime/parameters.h"
#include "llama_runtime/program.h"
#include "llama_runtime/reader/sexpr.h"

namespace lama::llama {

struct Diagnostic {
  SourceLocation where;
  std::string message;

  // "file:line:col: error: message"
  std::string ToString() const;
};

struct CheckResult {
  std::unique_ptr<Program> program;  // null when there are errors
  std::vector<Diagnostic> errors;    // sorted by position; at most kMaxDiagnostics

  bool ok() const { return errors.empty(); }
};

inline constexpr std::size_t kMaxDiagnostics = 25;

// Checks forms already read (the feedback planner's generated code, say). `file` names the
// program in messages.
CheckResult Check(std::vector<sexpr::Node> forms, const std::string& file, const RobotModel& robot,
                  const ParameterTable& parameters);

// Reads `text` with the shared reader, then checks it. A read error is the only diagnostic.
CheckResult ReadAndCheck(std::string_view text, const std::string& file, const RobotModel& robot,
                         const ParameterTable& parameters);

// Reads the program file `path` (at most 16 MiB) and checks it. An unreadable file is the only
// diagnostic, located at the file.
CheckResult ReadAndCheckFile(const std::string& path, const RobotModel& robot,
                             const ParameterTable& parameters);

}  // namespace lama::llama
