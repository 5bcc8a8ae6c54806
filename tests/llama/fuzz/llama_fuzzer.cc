// libFuzzer target for the LLAMA reader and checker (issue #4): any bytes must give either a
// checked program or located diagnostics - never a crash, a hang, a sanitizer report or an
// uncaught exception. Built by scripts/fuzz.sh (clang, -DLAMA_BUILD_FUZZ=ON); the seed corpus is
// tests/llama/fuzz/corpus, the golden programs and the example programs.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "engine/model/loader.h"
#include "llama_runtime/checker.h"

namespace {

const lama::RobotModel& Robot() {
  static const lama::RobotModel robot =
      lama::LoadRobot(LAMA_SOURCE_DIR "/robots/little_robot.yaml");
  return robot;
}

const lama::llama::ParameterTable& Parameters() {
  static const lama::llama::ParameterTable table = [] {
    lama::llama::ParameterTable t = lama::llama::ParameterTable::FromRobot(Robot());
    // The feedback planner's distances (V.4), so that thesis-style programs check.
    t.Set("x", 0.2, "fuzz");
    t.Set("y", 0.01, "fuzz");
    return t;
  }();
  return table;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const lama::llama::CheckResult r =
      lama::llama::ReadAndCheck(text, "fuzz.llama", Robot(), Parameters());
  // Either a program or at least one diagnostic, each with a message and a position.
  if (r.ok() != (r.program != nullptr)) std::abort();
  if (r.errors.size() > lama::llama::kMaxDiagnostics) std::abort();
  for (const lama::llama::Diagnostic& d : r.errors) {
    if (d.message.empty() || d.where.line < 1 || d.where.col < 1) std::abort();
  }
  return 0;
}
