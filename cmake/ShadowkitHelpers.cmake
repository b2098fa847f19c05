# Warnings every shadowkit target gets (pbrt_warnings in spirit).
add_library(shadowkit_warnings INTERFACE)
target_compile_options(shadowkit_warnings INTERFACE -Wall -Wextra -Wpedantic
  # Designated initializers that leave fields at their defaults are the point of option structs.
  -Wno-missing-field-initializers
  # GCC 12 reports std::string concatenation inlined at -O2 as overlapping memcpy (GCC PR 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(SHADOWKIT_WERROR)
  target_compile_options(shadowkit_warnings INTERFACE -Werror)
endif()

# The sanitizer configuration (ASan + UBSan), applied to every target when enabled.
if(SHADOWKIT_SANITIZE)
  # -O1, as ASan's documentation advises: UBSan at -O3 makes some units take minutes each to
  # compile, and the parsing tests spend their time in the uninstrumented CGAL units
  # (libgeom/CMakeLists.txt), which keep -O3.
  add_compile_options(-O1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Coverage instrumentation for libFuzzer in every unit the sanitizers instrument; only the
# harnesses link libFuzzer's driver (tests/fuzz), so tests and the CLI in the same build
# tree stay ordinary programs.
if(SHADOWKIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SHADOWKIT_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()


# shadowkit_add_test(NAME SOURCES a.cpp b.cpp [LIBS ...] [LABELS ...] [SANITIZE_SUBSET filter])
# One GoogleTest executable whose cases ctest lists one by one. SANITIZE_SUBSET (a gtest
# filter) names the cases that the sanitizer build also lists as sanitize.<case> with label
# sanitize-render: the renderer's whole suite under ASan is too slow for every CI run.
function(shadowkit_add_test name)
  cmake_parse_arguments(ARG "" "SANITIZE_SUBSET" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main shadowkit_warnings)
  target_compile_definitions(${name} PRIVATE
    SHADOWKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SHADOWKIT_CLI="$<TARGET_FILE:shadowkit>")
  include(GoogleTest)
  # One label per test: gtest_discover_tests splits a list value into separate arguments.
  list(LENGTH ARG_LABELS label_count)
  if(label_count GREATER 1)
    message(FATAL_ERROR "shadowkit_add_test(${name}): give at most one label")
  endif()
  gtest_discover_tests(${name}
    PROPERTIES LABELS "${ARG_LABELS}"
    DISCOVERY_TIMEOUT 60)
  # tests_<label> builds a label's tests and the CLI they run, nothing else: the sanitizer
  # configuration (scripts/test.sh) builds only tests_parse.
  if(label_count EQUAL 1)
    set(group tests_${ARG_LABELS})
    if(NOT TARGET ${group})
      add_custom_target(${group})
      add_dependencies(${group} shadowkit)
    endif()
    add_dependencies(${group} ${name})
  endif()
  if(SHADOWKIT_SANITIZE AND ARG_SANITIZE_SUBSET)
    gtest_discover_tests(${name}
      TEST_PREFIX "sanitize."
      TEST_FILTER "${ARG_SANITIZE_SUBSET}"
      PROPERTIES LABELS sanitize-render
      DISCOVERY_TIMEOUT 60)
    if(NOT TARGET tests_sanitize-render)
      add_custom_target(tests_sanitize-render)
      add_dependencies(tests_sanitize-render shadowkit)
    endif()
    add_dependencies(tests_sanitize-render ${name})
  endif()
endfunction()
