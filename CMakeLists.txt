# ftforce — fault-tolerant force in human-robot cooperation.
# Room: the build (pkg). The core library ftforce::ftforce (static, and shared when
# FTFORCE_BUILD_SHARED), the simulation library ftforce::sim, the CLI (ftforce), the test
# suite, the benchmarks, the install layout and the Debian packages. Source files are added
# to FTFORCE_CORE_SOURCES (needs neither MuJoCo nor Python) or FTFORCE_SIM_SOURCES.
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
# The shared core library (libftforce.so.MAJOR.MINOR) beside the static one: what a
# controller plugin or any program links by default from the installed package.
option(FTFORCE_BUILD_SHARED "Build the core library also as a shared library (libftforce.so)" ON)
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
  # header are all the simulation needs; cmake/ftforceMujoco.cmake finds them and makes the
  # target ftforce::mujoco, here and in an installed package's config (so the exported
  # targets name the target, never the path of this machine's libmujoco.so).
  include(cmake/ftforceMujoco.cmake)
  if(NOT TARGET ftforce::mujoco)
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

# --- the version header (ftforce/version.hpp) ------------------------------------------------
# Generated into the build folder's include/, installed beside the other headers; the CLI's
# --version, Python's __version__ and ftforce::version() read it.
set(FTFORCE_GENERATED_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/include)
configure_file(cmake/version.hpp.in ${FTFORCE_GENERATED_INCLUDE_DIR}/ftforce/version.hpp @ONLY)

# --- the core library: ftforce::ftforce ---------------------------------------------------------
# The model, kinematics, the Solver, scenarios, analysis and reports: neither MuJoCo nor
# Python. Engineers adding a file of the core add it here; both builds below take the list.
set(FTFORCE_CORE_SOURCES
  src/chain.cpp
  src/dh_table.cpp
  src/robots.cpp
  src/kinematics.cpp
  src/ik.cpp
  src/cartesian.cpp
  src/task_fault.cpp
  src/bvls.cpp
  src/solver.cpp
  src/paper.cpp
  src/urdf.cpp
  src/bundled.cpp
  src/scenario.cpp
  src/scenario_analysis.cpp
  src/scenario_cartesian.cpp
  src/scenario_robot.cpp
  src/scenario_schema.cpp
  src/scenario_simulation.cpp
  src/scenario_state.cpp
  src/yaml_reader.cpp
  src/report.cpp
  src/report_tables.cpp
  src/input.cpp
  src/limits.cpp
  src/number.cpp
  src/suggest.cpp
  src/analysis.cpp
  src/optimize.cpp
  src/optimize_report.cpp
  src/sweep.cpp
  src/threads.cpp
  src/version.cpp
  src/sim/fault_controller.cpp
)
# Where a program finds the bundled robot files when neither FTFORCE_ROBOTS_DIR nor a folder
# beside its binary has them (bundled.hpp): the Debian package's folder by default, so that
# a program linked with the static library from the package finds them wherever it runs.
set(FTFORCE_FALLBACK_ROBOTS_DIR "/usr/${CMAKE_INSTALL_DATADIR}/ftforce/robots" CACHE STRING
    "Robot folder searched last by the library (empty: none); the .deb installs it there")

# Everything both builds of the core share. Private dependencies stay private: a program
# linking the shared library sees Eigen only; the static one also needs urdfdom and yaml-cpp
# at link time (nlohmann_json is header-only and stays in the build).
function(ftforce_core_target target)
  target_sources(${target} PRIVATE ${FTFORCE_CORE_SOURCES})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${FTFORCE_GENERATED_INCLUDE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC Eigen3::Eigen)
  target_link_libraries(${target} PRIVATE urdfdom::urdfdom_model yaml-cpp
                        $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> Threads::Threads ${CMAKE_DL_LIBS})
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE ${FTFORCE_WARNINGS})
  target_compile_definitions(${target} PRIVATE FTFORCE_FALLBACK_ROBOTS_DIR="${FTFORCE_FALLBACK_ROBOTS_DIR}")
  if(FTFORCE_EIGEN_NO_MALLOC)
    target_compile_definitions(${target} PUBLIC EIGEN_RUNTIME_NO_MALLOC FTFORCE_EIGEN_NO_MALLOC)
  endif()
  # Inline functions and template instances of the headers (Eigen's, the standard library's,
  # ftforce's own) are never part of what the library exports: every user has its own.
  set_target_properties(${target} PROPERTIES VISIBILITY_INLINES_HIDDEN ON)
endfunction()

# The static library (libftforce.a): compiled with hidden visibility, so a shared object
# that links it (a controller plugin, the Python module) exports none of its symbols
# (docs/architecture.md, "What the libraries export"). The tests, the CLI, the benchmarks and
# Python link this one.
add_library(ftforce STATIC)
ftforce_core_target(ftforce)
set_target_properties(ftforce PROPERTIES CXX_VISIBILITY_PRESET hidden EXPORT_NAME ftforce_static)
add_library(ftforce::ftforce_static ALIAS ftforce)

# The shared library (libftforce.so.0.1): the same sources with default visibility, and a
# version script (cmake/ftforce.map) that exports the namespace ftforce and hides the rest
# (Eigen's, yaml-cpp's and the standard library's instances, ftforce::detail). Calls inside
# the library bind to the library's own functions (-fno-semantic-interposition,
# -Bsymbolic-functions), so only a program's calls into it go through the PLT; it needs (NEEDED)
# only the libraries it calls itself (--as-needed). SOVERSION
# MAJOR.MINOR: the package promises compatibility within a minor version
# (ftforceConfigVersion.cmake: SameMinorVersion), not across one.
if(FTFORCE_BUILD_SHARED)
  add_library(ftforce_shared SHARED)
  ftforce_core_target(ftforce_shared)
  set(FTFORCE_VERSION_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ftforce.map)
  target_compile_options(ftforce_shared PRIVATE -fno-semantic-interposition)
  target_link_options(ftforce_shared PRIVATE "LINKER:--version-script=${FTFORCE_VERSION_SCRIPT}"
                      "LINKER:-Bsymbolic-functions" "LINKER:--no-undefined" "LINKER:--as-needed")
  set_target_properties(ftforce_shared PROPERTIES
    OUTPUT_NAME ftforce EXPORT_NAME ftforce
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    LINK_DEPENDS ${FTFORCE_VERSION_SCRIPT})
  add_library(ftforce::ftforce ALIAS ftforce_shared)
else()
  add_library(ftforce::ftforce ALIAS ftforce)
endif()

# --- the simulation library: ftforce::sim ------------------------------------------------------
# The fault in time (simulation.hpp): MuJoCo, private; without it (FTFORCE_WITH_MUJOCO=OFF)
# simulation_none.cpp, whose entry points say so. Static, hidden like the core's; the CLI,
# Python, the tests and the benchmarks link it. Engineers adding a simulation file add it here.
set(FTFORCE_SIM_SOURCES
  src/simulation_report.cpp
)
if(FTFORCE_WITH_MUJOCO)
  list(APPEND FTFORCE_SIM_SOURCES src/simulation.cpp src/sim/mjcf.cpp src/sim/hold_sensor.cpp src/sim/human.cpp
       src/sim/summary.cpp src/sim/events.cpp)
else()
  list(APPEND FTFORCE_SIM_SOURCES src/simulation_none.cpp)
endif()
add_library(ftforce_sim STATIC ${FTFORCE_SIM_SOURCES})
target_link_libraries(ftforce_sim PUBLIC ftforce PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
if(FTFORCE_WITH_MUJOCO)
  target_link_libraries(ftforce_sim PRIVATE ftforce::mujoco)
endif()
target_compile_options(ftforce_sim PRIVATE ${FTFORCE_WARNINGS})
set_target_properties(ftforce_sim PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                      EXPORT_NAME sim)
add_library(ftforce::sim ALIAS ftforce_sim)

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
  apps/ftforce/cmd_ik.cpp
  apps/ftforce/cmd_optimize.cpp
)
set_target_properties(ftforce_cli PROPERTIES OUTPUT_NAME ftforce)
target_link_libraries(ftforce_cli PRIVATE ftforce ftforce_sim CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(ftforce_cli PRIVATE ${FTFORCE_WARNINGS})
# src/text.hpp: the library's quoting of echoed values (cut at 80 characters, escaped).
target_include_directories(ftforce_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

# --- the bundled robot files (robots/, bundled.hpp) ------------------------------------------
# The build folder mirrors the install layout: build/share/ftforce/robots is a link to the
# source tree's robots/, so binaries of the build find the files as installed ones find theirs.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/share/ftforce)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/robots ${CMAKE_CURRENT_BINARY_DIR}/share/ftforce/robots SYMBOLIC)

# --- install (cmake --install; each file in one component, one Debian package each) ---------
#   runtime  libftforce.so.0.1                                  -> libftforce0.1
#   data     share/ftforce/robots                               -> ftforce-data
#   dev      headers, libftforce.a, the .so link, CMake, pkg-config -> libftforce-dev
#   sim_dev  libftforce_sim.a, simulation.hpp, its CMake targets -> libftforce-sim-dev
#   cli      bin/ftforce                                        -> ftforce
#   python   the Python package (python/CMakeLists.txt)         -> python3-ftforce
include(CMakePackageConfigHelpers)
set(FTFORCE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ftforce)
install(DIRECTORY robots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ftforce/robots COMPONENT data)
install(TARGETS ftforce EXPORT ftforceTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
if(FTFORCE_BUILD_SHARED)
  install(TARGETS ftforce_shared EXPORT ftforceTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT dev)
endif()
install(DIRECTORY include/ftforce DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev
        PATTERN simulation.hpp EXCLUDE)
install(FILES ${FTFORCE_GENERATED_INCLUDE_DIR}/ftforce/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ftforce COMPONENT dev)
install(EXPORT ftforceTargets NAMESPACE ftforce:: FILE ftforceTargets.cmake
        DESTINATION ${FTFORCE_CMAKE_DIR} COMPONENT dev)
# The simulation: its own export set, read by find_package(ftforce COMPONENTS sim).
install(TARGETS ftforce_sim EXPORT ftforceSimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT sim_dev)
install(FILES include/ftforce/simulation.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ftforce COMPONENT sim_dev)
install(EXPORT ftforceSimTargets NAMESPACE ftforce:: FILE ftforceSimTargets.cmake
        DESTINATION ${FTFORCE_CMAKE_DIR} COMPONENT sim_dev)
if(FTFORCE_WITH_MUJOCO)
  install(FILES cmake/ftforceMujoco.cmake DESTINATION ${FTFORCE_CMAKE_DIR} COMPONENT sim_dev)
endif()
configure_package_config_file(cmake/ftforceConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ftforceConfig.cmake
  INSTALL_DESTINATION ${FTFORCE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ftforceConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ftforceConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/ftforceConfigVersion.cmake
        DESTINATION ${FTFORCE_CMAKE_DIR} COMPONENT dev)
# pkg-config (ftforce.pc): the shared library when built, else the static one with its
# dependencies in Libs. Paths relative to the file (${pcfiledir}), so any prefix works.
file(RELATIVE_PATH FTFORCE_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
set(FTFORCE_PC_PRIVATE "-lurdfdom_model -lyaml-cpp -pthread")
if(CMAKE_DL_LIBS)
  string(APPEND FTFORCE_PC_PRIVATE " -l${CMAKE_DL_LIBS}")
endif()
if(FTFORCE_BUILD_SHARED)
  set(FTFORCE_PC_LIBS "-lftforce")
else()
  set(FTFORCE_PC_LIBS "-lftforce ${FTFORCE_PC_PRIVATE}")
endif()
configure_file(cmake/ftforce.pc.in ${CMAKE_CURRENT_BINARY_DIR}/ftforce.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ftforce.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
install(TARGETS ftforce_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)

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

# --- the Debian packages (make package: build/<package>_<version>_<arch>.deb, one per component) ---
# Last: it reads what python/ sets (the Python version of the extension).
include(cmake/ftforcePackage.cmake)
