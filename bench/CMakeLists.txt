# Benchmarks (Google Benchmark): ftforce's solve path against the baseline a user would
# write from the paper (KDL + Eigen::MatrixXd + JacobiSVD). See BENCHMARKS.md.
find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)
file(GLOB FTFORCE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(FTFORCE_BENCH_SOURCES)
  add_executable(ftforce_bench ${FTFORCE_BENCH_SOURCES})
  target_include_directories(ftforce_bench PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(ftforce_bench PRIVATE ftforce ftforce_sim ${orocos_kdl_LIBRARIES} benchmark::benchmark)
  target_compile_options(ftforce_bench PRIVATE ${FTFORCE_WARNINGS})
endif()
# The solve benchmarks against the shared library (libftforce.so), for the static/shared
# comparison in BENCHMARKS.md: `cmake --build build --target ftforce_bench_shared`.
if(TARGET ftforce_shared)
  add_executable(ftforce_bench_shared EXCLUDE_FROM_ALL bench_solve.cpp baseline.cpp)
  target_include_directories(ftforce_bench_shared PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(ftforce_bench_shared PRIVATE ftforce_shared ${orocos_kdl_LIBRARIES} benchmark::benchmark)
  target_compile_options(ftforce_bench_shared PRIVATE ${FTFORCE_WARNINGS})
endif()

# The IK protocol (bench/ik/ik_protocol.cpp, BENCHMARKS.md "Inverse kinematics"): a program of
# its own, as one run is a fixed count of solves per robot and solver, reported as a success
# rate beside the time. It builds its KDL chains with the tests' helper (tests/support).
add_executable(ftforce_bench_ik ${CMAKE_CURRENT_SOURCE_DIR}/ik/ik_protocol.cpp)
target_include_directories(ftforce_bench_ik PRIVATE ${PROJECT_SOURCE_DIR}/tests ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(ftforce_bench_ik PRIVATE ftforce ${orocos_kdl_LIBRARIES})
target_compile_options(ftforce_bench_ik PRIVATE ${FTFORCE_WARNINGS})
