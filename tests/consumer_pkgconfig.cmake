# tests/consumer_pkgconfig.cmake (room: pkg) — a build without CMake finds ftforce through
# pkg-config alone, in the installed and moved package (consumer_install.cmake): its version,
# and the compile and link flags with which the README's quickstart builds and runs.
# Inputs: WORK_DIR (the fixture's), SOURCE_DIR, VERSION, PKG_CONFIG, CXX.
cmake_minimum_required(VERSION 3.25)  # the policies of the project (CMP0007: lists keep empty entries)
set(prefix "${WORK_DIR}/prefix")
set(ENV{PKG_CONFIG_PATH} "${prefix}/lib/pkgconfig")
execute_process(COMMAND ${PKG_CONFIG} --modversion ftforce OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT version STREQUAL VERSION)
  message(FATAL_ERROR "pkg-config --modversion ftforce: '${version}' (${rc}), expected ${VERSION}")
endif()
execute_process(COMMAND ${PKG_CONFIG} --cflags --libs ftforce OUTPUT_VARIABLE flags OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config --cflags --libs ftforce failed: ${rc}")
endif()
# The flags point into the moved prefix (pkg-config resolves ${pcfiledir}) and at Eigen.
string(REGEX MATCH "-I([^ ]*ftforce[^ ]*|[^ ]*prefix[^ ]*)" include "${flags}")
string(REGEX MATCH "-L([^ ]+)" libdir "${flags}")
file(REAL_PATH "${CMAKE_MATCH_1}" libdir_real)
string(REGEX REPLACE "^-I" "" include "${include}")
file(REAL_PATH "${include}" include_real)
file(REAL_PATH "${prefix}" prefix_real)
if(NOT include_real STREQUAL "${prefix_real}/include" OR NOT libdir_real STREQUAL "${prefix_real}/lib"
   OR NOT flags MATCHES "-I[^ ]*eigen3")
  message(FATAL_ERROR "pkg-config's flags do not point at the package (${include_real}, ${libdir_real}) and Eigen: ${flags}")
endif()
separate_arguments(flag_list UNIX_COMMAND "${flags}")
set(out "${WORK_DIR}/pkgconfig")
file(REMOVE_RECURSE "${out}")
file(MAKE_DIRECTORY "${out}")
execute_process(COMMAND ${CXX} -std=c++20 -O2 -Wall -Wextra -Wpedantic -Werror "${SOURCE_DIR}/examples/01_quickstart.cpp"
                        ${flag_list} "-Wl,-rpath,${prefix}/lib" -o "${out}/quickstart"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the quickstart does not build with pkg-config's flags (${flags}):\n${err}")
endif()
execute_process(COMMAND "${out}/quickstart" WORKING_DIRECTORY "${out}" RESULT_VARIABLE rc OUTPUT_VARIABLE run)
if(NOT rc EQUAL 0 OR NOT run MATCHES "optimal +ok")
  message(FATAL_ERROR "the quickstart built with pkg-config failed (${rc}):\n${run}")
endif()
message(STATUS "pkg-config ftforce ${version}: ${flags}; the quickstart builds and runs")
