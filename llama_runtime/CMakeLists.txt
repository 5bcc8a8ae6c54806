# The LLAMA runtime. The reader is a separate target with no dependency on the interpreter: the
# strategy language and the scenario files reuse it.
lama_library(lama_reader SOURCES reader/sexpr.cc DEPS lama_common)

# Checking (and compiling) LLAMA programs: what the feedback planner, `lama exec` and the fuzzer
# need before anything moves. No JSON, no robot implementation.
lama_library(lama_llama_check
  SOURCES value.cc reff.cc parameters.cc builtins.cc checker.cc
  DEPS lama_reader lama_robot fmt::fmt)

# Running checked programs against a Robot, with the JSON-lines trace.
lama_library(lama_llama
  SOURCES motion.cc interpreter.cc trace.cc
  DEPS lama_llama_check nlohmann_json::nlohmann_json)

# Predictions of the feedback planner and their validation against a trace (issue #9).
lama_library(lama_validation SOURCES predictions.cc validation.cc
  DEPS lama_llama nlohmann_json::nlohmann_json)
