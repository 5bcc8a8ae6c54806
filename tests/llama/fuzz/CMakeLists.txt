# The LLAMA reader + checker fuzzer (issue #4). Configured only with -DLAMA_BUILD_FUZZ=ON and
# clang; scripts/fuzz.sh builds and runs it.
add_executable(llama_fuzzer llama_fuzzer.cc)
target_link_libraries(llama_fuzzer PRIVATE lama_llama_check lama_model)
target_compile_definitions(llama_fuzzer PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_options(llama_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
