#pragma once
// The Lisp functions LLAMA programs call (Appendix 1: "any LISP statement is also a legal LLAMA
// statement"): arithmetic with the thesis's Maclisp flonum forms (+$ -$ *$ //$, Fig 5.2),
// comparisons, and a few list and logic functions. Special forms (SETQ, COND, PROG, motions, ...)
// are not here: the checker compiles them itself.
//
// Every builtin is pure, so the checker folds calls whose arguments are constants.

#include <string_view>

#include "llama_runtime/program.h"

namespace lama::llama {

struct Builtin {
  const char* name;
  int min_args;
  int max_args;  // -1: any number
  bool numeric_args;
  Type result;
  // Throws Fault for arguments it cannot use.
  Value (*apply)(const Value* args, int n);
};

// The builtin named `upper_name`, or nullptr.
const Builtin* FindBuiltin(std::string_view upper_name);
int BuiltinIndex(const Builtin& b);
const Builtin& BuiltinAt(int index);
// Every builtin's name, for "did you mean" suggestions.
std::vector<std::string_view> BuiltinNames();

// The number in `v`, or a Fault naming `what` ("an argument of +").
double ExpectNumber(const Value& v, const char* what);

}  // namespace lama::llama
