#pragma once
// Errors shared by every module.
//
// - InputError: the user's input (a file, a flag, a program) is wrong. Carries the location and a
//   message; the CLI prints it as `FILE:LINE:COL: error: message` and exits 2.
// - InternalError: a broken invariant inside LAMA (a bug). Thrown by LAMA_CHECK, which is always
//   on; LAMA_DCHECK is the debug-only variant for hot paths.
// Expected failures of a computation (no grasp, no path, infeasible plan) are not errors: they are
// returned as status values by the module that computes them.

#include <stdexcept>
#include <string>
#include <utility>

#include "engine/common/source_location.h"

namespace lama {

class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, std::string message)
      : std::runtime_error(where.ToString() + ": error: " + message),
        where_(std::move(where)),
        message_(std::move(message)) {}

  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// Thrown when the input is acceptable but a result cannot exist (exit code 3 at the CLI), e.g. a
// prerequisite that no placement can satisfy.
class InfeasibleError : public std::runtime_error {
 public:
  explicit InfeasibleError(const std::string& what) : std::runtime_error(what) {}
};

class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& what) : std::logic_error(what) {}
};

[[noreturn]] void ThrowCheckFailure(const char* condition, const char* file, int line,
                                    const std::string& detail);

}  // namespace lama

// Always-on invariant check: throws lama::InternalError naming the condition, file and line.
#define LAMA_CHECK(condition)                                                        \
  do {                                                                               \
    if (!(condition)) ::lama::ThrowCheckFailure(#condition, __FILE__, __LINE__, ""); \
  } while (false)

#define LAMA_CHECK_MSG(condition, detail)                                                  \
  do {                                                                                     \
    if (!(condition)) ::lama::ThrowCheckFailure(#condition, __FILE__, __LINE__, (detail)); \
  } while (false)

#ifndef NDEBUG
#define LAMA_DCHECK(condition) LAMA_CHECK(condition)
#else
#define LAMA_DCHECK(condition) \
  do {                         \
  } while (false)
#endif
