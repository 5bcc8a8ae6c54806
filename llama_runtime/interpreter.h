#pragma once
// The LLAMA interpreter: runs a checked Program against a Robot (robots/robot.h).
//
// Every motion is resolved into a MotionRequest (motion.h) from the program's view only - axis
// readings and wrist forces - and executed with Robot::Move; the result (POSITION, FORCE, TIME)
// is what CONTACT? and GETMF then see. Ground truth is read only to copy the simulator's contacts
// into the trace record, never into the program's values.
//
// A run ends in one of three ways: the program finished; it raised (ERROR ...) (the thesis's
// error branches, V.3.2); or it faulted - something only the run could find wrong with the
// program (a LOCAL-REF that is not a multiple of pi/2 rotation, a target outside the travel, a
// non-number where a number is needed, the statement budget spent). Each carries the location
// of the form.

#include <string>

#include "engine/common/source_location.h"
#include "llama_runtime/parameters.h"
#include "llama_runtime/program.h"
#include "llama_runtime/trace.h"
#include "robots/robot.h"

namespace lama::llama {

struct RunOptions {
  // Evaluated forms (calls and special forms; constants and variables are free) before the run
  // is stopped as a fault: a program that loops forever must not hang `lama exec`.
  long long max_statements = 200'000'000;
  int max_call_depth = 1000;  // nested user function calls
  // Motions before the run is stopped as a fault: a loop of motions that make no progress (a
  // step below the axis resolution) must not hang either; a real program makes tens.
  int max_motions = 20'000;
};

struct RunResult {
  enum class Status { kFinished, kRaised, kFault };
  Status status = Status::kFinished;
  std::string message;   // kRaised: the ERROR's message ("" for a bare (ERROR)); kFault: why
  SourceLocation where;  // kRaised: the ERROR form; kFault: the form that failed
  int motions = 0;       // motions executed (records in the trace)
  long long statements = 0;
  Value value;  // the value of the last top-level form (kFinished)
};
const char* ToString(RunResult::Status s);  // "finished", "raised", "fault"

// `trace` may be null. Throws nothing for the program's own problems (they are RunResults);
// InternalError only for a bug.
RunResult RunProgram(const Program& program, Robot& robot, const ParameterTable& parameters,
                     TraceSink* trace, const RunOptions& options = {});

}  // namespace lama::llama
