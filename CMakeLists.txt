# ftforce — fault-tolerant force in human-robot cooperation.
# One library (ftforce::ftforce), one CLI (ftforce), the test suite, the benchmarks.
cmake_minimum_required(VERSION 3.25)
project(ftforce VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Minimal force jump when a robot joint locks during human-robot cooperation")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FTFORCE_BUILD_TESTS "Build the test suite" ON)
option(FTFORCE_BUILD_BENCH "Build the benchmarks (ftforce_bench)" ON)
option(FTFORCE_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(FTFORCE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FTFORCE_BUILD_PYTHON "Build the Python package ftforce (pybind11; python/)" ON)
# The physics simulation of a fault (ftforce simulate, docs/simulation.md) needs MuJoCo
# (Debian libmujoco-dev); OFF builds everything else, and `simulate` then says it is missing.
option(FTFORCE_WITH_MUJOCO "Build the MuJoCo simulation of a fault (ftforce simulate)" ON)
option(FTFORCE_EIGEN_NO_MALLOC "Define EIGEN_RUNTIME_NO_MALLOC so the solve path asserts it never allocates (needs assertions: no NDEBUG)" OFF)

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
if(FTFORCE_WITH_MUJOCO)
  # Not find_package(mujoco): Debian's 2.2.2 config names a qhull include folder that the
  # package does not install, and CMake rejects the imported target. The library and its
  # header are all the simulation needs.
  find_path(FTFORCE_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(FTFORCE_MUJOCO_LIBRARY mujoco)
  if(NOT FTFORCE_MUJOCO_INCLUDE_DIR OR NOT FTFORCE_MUJOCO_LIBRARY)
    message(FATAL_ERROR "FTFORCE_WITH_MUJOCO is ON but MuJoCo was not found (Debian: apt install libmujoco-dev; "
                        "or configure with -DFTFORCE_WITH_MUJOCO=OFF)")
  endif()
endif()

if(FTFORCE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC 12 misreports std::regex internals as maybe-uninitialized under -fsanitize at -O1.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
# Fuzzing (clang only; fuzz/CMakeLists.txt checks): the whole library under ASan+UBSan with
# libFuzzer's coverage instrumentation; the fuzz targets add -fsanitize=fuzzer at link time.
if(FTFORCE_BUILD_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fsanitize=fuzzer-no-link -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(FTFORCE_WARNINGS -Wall -Wextra -Wpedantic)

# --- the library -----------------------------------------------------------------------
add_library(ftforce
  src/chain.cpp
  src/robots.cpp
  src/kinematics.cpp
  src/task_fault.cpp
  src/bvls.cpp
  src/solver.cpp
  src/paper.cpp
  src/urdf.cpp
  src/bundled.cpp
  src/scenario.cpp
  src/report.cpp
  src/input.cpp
  src/number.cpp
  src/analysis.cpp
  src/sweep.cpp
  src/threads.cpp
  src/simulation_report.cpp
)
if(FTFORCE_WITH_MUJOCO)
  target_sources(ftforce PRIVATE src/simulation.cpp)
  target_include_directories(ftforce PRIVATE ${FTFORCE_MUJOCO_INCLUDE_DIR})
  target_link_libraries(ftforce PRIVATE ${FTFORCE_MUJOCO_LIBRARY})
else()
  target_sources(ftforce PRIVATE src/simulation_none.cpp)
endif()
add_library(ftforce::ftforce ALIAS ftforce)
target_link_libraries(ftforce PRIVATE urdfdom::urdfdom_model)
target_link_libraries(ftforce PRIVATE yaml-cpp nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_include_directories(ftforce PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ftforce PUBLIC Eigen3::Eigen)
target_link_libraries(ftforce PRIVATE Threads::Threads)
target_compile_features(ftforce PUBLIC cxx_std_20)
target_compile_options(ftforce PRIVATE ${FTFORCE_WARNINGS})
if(FTFORCE_EIGEN_NO_MALLOC)
  target_compile_definitions(ftforce PUBLIC EIGEN_RUNTIME_NO_MALLOC FTFORCE_EIGEN_NO_MALLOC)
endif()

# --- the command-line tool ---------------------------------------------------------------
add_executable(ftforce_cli
  apps/ftforce/main.cpp
  apps/ftforce/cli_common.cpp
  apps/ftforce/cmd_robots.cpp
  apps/ftforce/cmd_kinematics.cpp
  apps/ftforce/cmd_solve.cpp
  apps/ftforce/cmd_paper.cpp
  apps/ftforce/cli_analysis.cpp
  apps/ftforce/cmd_faults.cpp
  apps/ftforce/cmd_sweep.cpp
  apps/ftforce/cmd_simulate.cpp
  apps/ftforce/signals.cpp
)
set_target_properties(ftforce_cli PROPERTIES OUTPUT_NAME ftforce)
target_link_libraries(ftforce_cli PRIVATE ftforce CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(ftforce_cli PRIVATE ${FTFORCE_WARNINGS})
# src/text.hpp: the library's quoting of echoed values (cut at 80 characters, escaped).
target_include_directories(ftforce_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# `ftforce --version` prints the project version above.
target_compile_definitions(ftforce_cli PRIVATE FTFORCE_VERSION="${PROJECT_VERSION}")

# --- the bundled robot files (robots/, bundled.hpp) ------------------------------------------
# The build folder mirrors the install layout: build/share/ftforce/robots is a link to the
# source tree's robots/, so binaries of the build find the files as installed ones find theirs.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/share/ftforce)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/robots ${CMAKE_CURRENT_BINARY_DIR}/share/ftforce/robots SYMBOLIC)
install(DIRECTORY robots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ftforce/robots)

# --- install and package config (find_package(ftforce)) ------------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS ftforce EXPORT ftforceTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ftforce_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ftforce DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT ftforceTargets NAMESPACE ftforce:: FILE ftforceTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ftforce)
configure_package_config_file(cmake/ftforceConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ftforceConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ftforce)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ftforceConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ftforceConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/ftforceConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ftforce)

# --- a Debian package (make package: build/ftforce_<version>_<arch>.deb) -----------------------
# Depends is computed by dpkg-shlibdeps from the libraries the binaries link, not typed here.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ftforce)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "ftforce developers <dev@ftforce.invalid>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# What the Python module imports is not linked, so dpkg-shlibdeps cannot see it: named here.
if(FTFORCE_BUILD_PYTHON)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-numpy")
  # ftforce.plot draws with matplotlib, ftforce.sweep returns pandas DataFrames, and
  # ftforce.distributed runs sweeps on a Dask cluster: imported only when used.
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib, python3-pandas")
  set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-distributed")
endif()
set(CPACK_OUTPUT_FILE_PREFIX ${CMAKE_CURRENT_BINARY_DIR})
include(CPack)

# --- tests and benchmarks --------------------------------------------------------------------
if(FTFORCE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FTFORCE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(FTFORCE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FTFORCE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
