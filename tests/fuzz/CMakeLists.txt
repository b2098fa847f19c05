# libFuzzer harnesses (SHADOWKIT_FUZZ, clang): one per reader, one for validate + repair.
# scripts/fuzz.sh seeds them from the corpus and runs them; each finding is kept under
# regressions/<harness>/ and replayed by ctest (label fuzz) on every sanitizer run.
add_library(fuzz_support STATIC fuzz_support.cpp)
target_include_directories(fuzz_support PUBLIC .)
target_link_libraries(fuzz_support PUBLIC geom PRIVATE shadowkit_warnings)

add_custom_target(fuzzers)

# shadowkit_add_fuzzer(NAME SOURCES ... [DEFINITIONS ...]): the harness fuzz_NAME and the
# ctest fuzz_regressions_NAME that runs it once on every file of regressions/NAME.
function(shadowkit_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEFINITIONS" ${ARGN})
  add_executable(fuzz_${name} ${ARG_SOURCES})
  target_compile_definitions(fuzz_${name} PRIVATE ${ARG_DEFINITIONS})
  # The readers' internal headers (io/, gltf/) are what the harnesses call.
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/libgeom/src)
  target_link_libraries(fuzz_${name} PRIVATE fuzz_support geom nlohmann_json::nlohmann_json
    shadowkit_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers fuzz_${name})
  add_test(NAME fuzz_regressions_${name}
    COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:fuzz_${name}>
      -DINPUTS=${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/replay.cmake)
  set_tests_properties(fuzz_regressions_${name} PROPERTIES LABELS fuzz)
endfunction()

foreach(format obj ply off stl)
  shadowkit_add_fuzzer(${format} SOURCES mesh_reader_fuzz.cpp
    DEFINITIONS SHADOWKIT_FUZZ_READER=read_${format})
endforeach()
shadowkit_add_fuzzer(gltf SOURCES gltf_fuzz.cpp)
shadowkit_add_fuzzer(prepared SOURCES prepared_fuzz.cpp)
shadowkit_add_fuzzer(validate_repair SOURCES validate_repair_fuzz.cpp)
