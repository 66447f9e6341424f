# libFuzzer targets (FTFORCE_BUILD_FUZZ=ON; clang only). The top-level CMakeLists.txt
# compiles everything with -fsanitize=address,undefined -fsanitize=fuzzer-no-link when the
# option is on; the targets here link libFuzzer's main with -fsanitize=fuzzer.
#   fuzz_scenario   scenario YAML -> Solver -> report (fuzz/fuzz_scenario.cpp)
#   fuzz_urdf       URDF XML -> Chain -> kinematics (fuzz/fuzz_urdf.cpp)
#   fuzz-smoke      runs both over their seed corpus (tests/fuzz/<target>/) and exits
#   fuzz-regressions  runs each input of tests/fuzz/crashes/<target>/ (bugs found by fuzzing,
#                   not fixed yet: this target fails until they are; then move the inputs
#                   into tests/fuzz/<target>/, where fuzz-smoke keeps them fixed)
# Long runs: docs/testing.md, section "Fuzzing".
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR
    "FTFORCE_BUILD_FUZZ needs clang (libFuzzer), but CMAKE_CXX_COMPILER is "
    "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}. Configure a fresh build folder with "
    "CXX=clang++ (e.g. `make test-fuzz`), or turn FTFORCE_BUILD_FUZZ off.")
endif()

set(FTFORCE_FUZZ_CORPUS ${PROJECT_SOURCE_DIR}/tests/fuzz)

add_executable(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE ftforce yaml-cpp nlohmann_json::nlohmann_json)

add_executable(fuzz_urdf fuzz_urdf.cpp)
target_link_libraries(fuzz_urdf PRIVATE ftforce tinyxml)

foreach(target fuzz_scenario fuzz_urdf)
  target_compile_options(${target} PRIVATE ${FTFORCE_WARNINGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# Each seed input once (-runs=0: run the corpus, then exit), with the dictionary (so a
# broken .dict fails here too). Seconds, for CI. A crash or a broken invariant fails it.
add_custom_target(fuzz-smoke
  COMMAND $<TARGET_FILE:fuzz_scenario> -runs=0 -timeout=10 -rss_limit_mb=2048
          -dict=${CMAKE_CURRENT_SOURCE_DIR}/scenario.dict ${FTFORCE_FUZZ_CORPUS}/scenario
  COMMAND $<TARGET_FILE:fuzz_urdf> -runs=0 -timeout=10 -rss_limit_mb=2048
          -dict=${CMAKE_CURRENT_SOURCE_DIR}/urdf.dict ${FTFORCE_FUZZ_CORPUS}/urdf
  DEPENDS fuzz_scenario fuzz_urdf
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "fuzz-smoke: fuzz_scenario and fuzz_urdf over their seed corpus"
  VERBATIM)

# The minimised inputs of the bugs docs/testing.md lists as open, one process each so that
# every one is reported. Fails while any of them still fails; passes when a folder is empty
# or gone (every finding of that target fixed, its inputs moved into the seed corpus).
add_custom_target(fuzz-regressions
  COMMAND sh -c "status=0; while [ $# -gt 0 ]; do for f in \"$2\"/*; do [ -e \"$f\" ] || continue; if \"$1\" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 \"$f\" >/dev/null 2>&1; then echo \"fixed: $f\"; else echo \"FAILS: $f\"; status=1; fi; done; shift 2; done; exit $status"
          sh $<TARGET_FILE:fuzz_scenario> ${FTFORCE_FUZZ_CORPUS}/crashes/scenario
             $<TARGET_FILE:fuzz_urdf> ${FTFORCE_FUZZ_CORPUS}/crashes/urdf
  DEPENDS fuzz_scenario fuzz_urdf
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "fuzz-regressions: the open fuzzing findings (tests/fuzz/crashes/)"
  VERBATIM)
