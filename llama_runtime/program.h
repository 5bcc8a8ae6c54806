#pragma once
// A checked LLAMA program, compiled for the interpreter.
//
// The checker (checker.h) turns the reader's forms into this tree: every symbol is resolved (a
// lexical variable's frame slot, a global's index, a builtin, a user function), every string
// literal is replaced by its parameter's value, motions are parsed into MotionSpec, and every node
// keeps the form it came from for locations in traces and errors. The interpreter never looks at
// symbols' names again, which is what makes it fast (bench/llama_bench.cc).

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/model/robot_model.h"
#include "llama_runtime/reader/sexpr.h"
#include "llama_runtime/value.h"
#include "robots/robot.h"

namespace lama::llama {

enum class Op : unsigned char {
  kConst,        // `constant`
  kLocal,        // slot `index` of the current frame
  kGlobal,       // global `index`
  kLocalRef,     // the current value of LOCAL-REF (dynamically bound)
  kReading,      // a reading (Reading `index`): (GETMF ZPOS), or bare ZPOS as Fig 5.3 writes it
  kSetLocal,     // (SETQ v e): args[0] into slot `index`
  kSetGlobal,    // args[0] into global `index`
  kSetLocalRef,  // args[0] into the innermost binding of LOCAL-REF
  kSetq,         // several assignments: args are kSet* nodes; the value is the last one's
  kBuiltin,      // builtin `index` applied to args
  kCall,         // user function `index` applied to args
  kVector,       // a literal list of numbers, (0.5 0.0 0.5) inside INCH, DEGREE, REF
  kUnit,         // INCH, MM, DEGREE, RADIAN: args[0] scaled by `number` (in constant), unit `index`
  kCond,         // args: kClause nodes
  kClause,       // args[0] the test, args[1..] the body
  kIf,           // args: test, then [, else]
  kProgn,        // args: body
  kAnd,          // Lisp AND / OR on values (not force options)
  kOr,
  kLet,      // args[0..n) initial values for `slots` (-1: binds LOCAL-REF), then the body
  kProg,     // `slots` start NIL; args are the statements; GO targets are statement indices
  kGo,       // jump to statement `index` of the innermost PROG
  kReturn,   // leave the innermost PROG with args[0] (or NIL)
  kMotion,   // CHANGE / MOVE: `motion`; args hold the position then the thresholds
  kSimult,   // args: kMotion nodes executed as one motion
  kContact,  // (CONTACT?) or (CONTACT? axis min max): `index` the Axis, args min and max
  kError,    // (ERROR message...): args, string literals as kConst strings
  kRef,      // (REF v1 v2 base): args; `index` 1 when written REFF (angles first by default)
  kAttach,   // (ATTACH r base)
};

// The readings GETMF knows (V.1.1), in LOCAL-REF.
enum class Reading : unsigned char {
  kXPos,
  kYPos,
  kZPos,
  kRPos,
  kGPos,
  kVRPos,
  kVGPos,
  kXForce,
  kYForce,
  kZForce,
  kRForce
};
const char* ToString(Reading r);  // "XPOS", ...

// The static type of an expression, as far as the checker knows it.
enum class Type : unsigned char { kAny, kNumber, kBool, kReff, kList, kSymbol, kString };
const char* ToString(Type t);  // "a number", ...

// A force option (Appendix 1): a boolean combination of tests on xforce yforce zforce rforce.
struct ForceTest {
  ForceCondition::Kind kind = ForceCondition::Kind::kTest;
  ForceChannel channel = ForceChannel::kX;            // local channel, kTest
  ForceCondition::Op op = ForceCondition::Op::kLess;  // kTest
  int threshold = -1;                                 // kTest: index into the motion's args
  std::vector<ForceTest> children;
  const sexpr::Node* form = nullptr;
};

struct MotionSpec {
  enum class Mode { kPlain, kWhile, kWith };
  bool relative = true;       // CHANGE axis BY amount; false: MOVE axis TO position
  Axis axis = Axis::kX;       // the local axis as written (R is RZ)
  bool has_position = false;  // args[0] is the amount / position
  Mode mode = Mode::kPlain;
  ForceTest condition;  // kWhile, kWith
};

struct Expr {
  Op op = Op::kConst;
  Type type = Type::kAny;  // static type (kAny when only the run knows)
  int index = 0;
  Value constant;
  std::vector<Expr> args;
  std::vector<int> slots;                    // kLet, kProg
  std::shared_ptr<const MotionSpec> motion;  // kMotion
  const sexpr::Node* form = nullptr;         // where it was written (never null after checking)

  const SourceLocation& loc() const { return form->loc; }
};

struct Function {
  std::string name;
  std::vector<int> param_slots;  // frame slot of each parameter; -1 for one named LOCAL-REF
  int frame_size = 0;
  Expr body;  // kProgn
  const sexpr::Node* form = nullptr;
};

// The compiled program. Not copyable: the Expr nodes point into `forms`.
struct Program {
  Program() = default;
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;

  std::string file;
  std::vector<sexpr::Node> forms;  // the source, as read
  std::vector<Function> functions;
  std::vector<std::string> globals;  // names, by index
  Expr toplevel;                     // kProgn of the top-level forms, DEFUNs removed
  int toplevel_frame_size = 0;
  int motion_statements = 0;  // CHANGE / MOVE forms in the text (for statistics)
};

// A run-time fault inside a builtin (division by zero, a non-number where a number is needed).
// The interpreter adds the location of the form.
class Fault : public std::runtime_error {
 public:
  explicit Fault(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace lama::llama
