# The LLAMA runtime. The reader is a separate target with no dependency on the interpreter: the
# strategy language and the scenario files reuse it.
lama_library(lama_reader SOURCES reader/sexpr.cc DEPS lama_common)
