# Shared compile settings and helpers for LAMA targets.

add_library(lama_options INTERFACE)
target_compile_options(lama_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(LAMA_WERROR)
  target_compile_options(lama_options INTERFACE -Werror)
endif()
if(LAMA_SANITIZE)
  target_compile_options(lama_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                -fno-sanitize-recover=undefined)
  target_link_options(lama_options INTERFACE -fsanitize=address,undefined)
endif()

# lama_library(NAME SOURCES ... DEPS ...): one static library per module, include root = repo root,
# so headers are included as "engine/geometry/rigid_transform.h".
function(lama_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(${name} PUBLIC lama_options ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

# lama_test(NAME LABEL SOURCES ... DEPS ...): a GoogleTest executable whose tests are registered with
# ctest and labelled with their module, so `ctest -L <module>` runs one module.
function(lama_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE lama_options ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             LAMA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_TIMEOUT 60)
  # The labels are set by a script ctest includes after the discovered tests: gtest_discover_tests'
  # PROPERTIES passes only the first element of a list value (LABELS "a;b" became LABELS a b, so
  # every label after the first was lost).
  set(labels ${ARG_LABEL} ${ARG_LABELS})
  set(script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${script}"
       "foreach(t IN LISTS ${name}_TESTS)\n"
       "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${labels}\")\n"
       "endforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${script}")
endfunction()
