# tests/consumer.cmake (room: pkg) — a project outside the tree (examples/consumer) builds
# against the installed, moved package (consumer_install.cmake) with find_package(ftforce),
# headers under -Wall -Wextra -Wpedantic -Werror, and what it builds runs:
#   - the quickstart linked with the shared library (NEEDED libftforce.so.MAJOR.MINOR) and
#     with the static one (no NEEDED libftforce);
#   - a program outside the prefix loads a bundled URDF by name: through the shared
#     library's own place, from the package's share/ftforce/robots; the static one searches
#     the build's fallback folder last (bundled.hpp);
#   - libftforce.so exports ftforce's symbols only (none of Eigen, yaml-cpp, urdfdom, the
#     standard library, ftforce::detail), its SONAME is libftforce.so.MAJOR.MINOR;
#   - a plugin (a shared object, hidden visibility, one entry point) linking the static
#     library exports no ftforce symbol, and one linking the shared library none either;
#     both load with dlopen and solve;
#   - with MuJoCo, find_package(ftforce COMPONENTS sim) links ftforce::sim;
#   - the installed CLI alone, from a folder outside any tree: the paper, a bundled URDF,
#     its own share/ftforce/robots, --version.
# Inputs: WORK_DIR (the fixture's), SOURCE_DIR, VERSION, SHARED, SIM, NM, READELF, FALLBACK.
cmake_minimum_required(VERSION 3.25)  # the policies of the project (CMP0007: lists keep empty entries)
set(prefix "${WORK_DIR}/prefix")
set(major_minor "")
string(REGEX MATCH "^[0-9]+\\.[0-9]+" major_minor "${VERSION}")
# Deep enough that no share/ftforce/robots is among the binaries' nearest 4 parent folders.
set(build "${WORK_DIR}/consumer/a/b/c/build")
file(REMOVE_RECURSE "${WORK_DIR}/consumer")
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/consumer" -B "${build}"
                        -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release -DFTFORCE_CONSUMER_SIM=${SIM}
                        "-DCMAKE_CXX_FLAGS=-Wall -Wextra -Wpedantic -Werror" -DCMAKE_NO_SYSTEM_FROM_IMPORTED=ON
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer with find_package(ftforce) failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${build}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed: ${rc}")
endif()
set(cwd "${WORK_DIR}/consumer/cwd")
file(MAKE_DIRECTORY "${cwd}")

function(run name expect_rc regex)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY "${cwd}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc STREQUAL expect_rc OR NOT "${out}${err}" MATCHES "${regex}")
    message(FATAL_ERROR "${name}: exit ${rc} (expected ${expect_rc}), output lacks '${regex}':\n${out}${err}")
  endif()
  message(STATUS "${name}: ${out}${err}")
  set(run_output "${out}${err}" PARENT_SCOPE)
endfunction()
function(dynamic_section file out_var)
  execute_process(COMMAND ${READELF} -d "${file}" OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "readelf -d ${file} failed")
  endif()
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()
# The demangled dynamic symbols a file defines, one per list entry.
function(defined_symbols file out_var)
  execute_process(COMMAND ${NM} -D -C --defined-only "${file}" OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "nm -D ${file} failed")
  endif()
  string(REPLACE ";" "," out "${out}")
  string(REPLACE "\n" ";" out "${out}")
  list(FILTER out EXCLUDE REGEX "^$")
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

# The quickstart, with both libraries.
foreach(program IN ITEMS quickstart quickstart_static)
  run(${program} 0 "optimal +ok" "${build}/${program}")
endforeach()
dynamic_section("${build}/quickstart_static" dyn)
if(dyn MATCHES "libftforce")
  message(FATAL_ERROR "quickstart_static needs a libftforce shared library:\n${dyn}")
endif()

# A bundled URDF by name, from outside the prefix.
# The static one: the folders near its binary, then the fallback, last.
if(EXISTS "${FALLBACK}")
  run(robot_files_static 0 "'${FALLBACK}'\nrobot folder: ${FALLBACK}\n" "${build}/robot_files_static")
else()
  run(robot_files_static 1 "^searched: '${build}/share/ftforce/robots' .* '${FALLBACK}'\n.*not found"
      "${build}/robot_files_static")
endif()

if(SHARED)
  dynamic_section("${build}/quickstart" dyn)
  if(NOT dyn MATCHES "NEEDED[^\n]*\\[libftforce\\.so\\.${major_minor}\\]")
    message(FATAL_ERROR "quickstart does not link libftforce.so.${major_minor}:\n${dyn}")
  endif()
  run(robot_files 0 "robot folder: ${prefix}/share/ftforce/robots\nur-noetic_ur5e.urdf: 6 joints" "${build}/robot_files")

  file(GLOB shared_library "${prefix}/lib/libftforce.so.${major_minor}")
  if(NOT shared_library)
    message(FATAL_ERROR "the install lacks lib/libftforce.so.${major_minor}")
  endif()
  dynamic_section("${shared_library}" dyn)
  if(NOT dyn MATCHES "SONAME[^\n]*\\[libftforce\\.so\\.${major_minor}\\]")
    message(FATAL_ERROR "libftforce.so's SONAME is not libftforce.so.${major_minor}:\n${dyn}")
  endif()
  defined_symbols("${shared_library}" symbols)
  list(LENGTH symbols exported)
  set(foreign ${symbols})
  list(FILTER foreign EXCLUDE REGEX " (typeinfo for |typeinfo name for |vtable for )?ftforce::")
  list(FILTER foreign EXCLUDE REGEX " A FTFORCE_[0-9.]+$")  # the version node itself
  set(internal ${symbols})
  list(FILTER internal INCLUDE REGEX "ftforce::detail::")
  if(foreign OR internal OR exported LESS 100)
    message(FATAL_ERROR "libftforce.so exports ${exported} symbols; not ftforce's: ${foreign}; internal: ${internal}")
  endif()
  message(STATUS "libftforce.so exports ${exported} symbols, all of the namespace ftforce")
endif()

# The plugins: what their dynamic symbol tables give away, and that they work.
foreach(kind IN ITEMS static shared)
  set(plugin "${build}/libplugin_${kind}.so")
  defined_symbols("${plugin}" symbols)
  list(LENGTH symbols all)
  set(ours ${symbols})
  list(FILTER ours INCLUDE REGEX "ftforce::|Eigen::")
  list(LENGTH ours count)
  if(count GREATER 0)
    message(FATAL_ERROR "the plugin linking ftforce::ftforce_${kind} exports ${count} ftforce and Eigen symbols: ${ours}")
  endif()
  message(STATUS "plugin_${kind}: ${all} exported symbols, none of ftforce or Eigen")
  run(plugin_host_${kind} 0 "plugin status: 0" "${build}/plugin_host" "${plugin}")
endforeach()

if(SIM)
  run(sim_available 0 "simulation available: yes" "${build}/sim_available")
endif()

# The installed CLI stands alone.
set(cli "${prefix}/bin/ftforce")
run("ftforce --version" 0 "^ftforce ${VERSION}\n$" "${cli}" --version)
run("ftforce paper" 0 "44 of 52 printed values reproduced" "${cli}" paper)
run("ftforce kinematics --urdf" 0 "\"robot\": \"ur5e_robot\"" "${cli}" kinematics --urdf ur-noetic_ur5e.urdf
    --q 0,-1.2,1.5,0,1.5,0 --format json)
run("ftforce robots" 0 "\"urdf_folder\": \"${prefix}/share/ftforce/robots\"" "${cli}" robots --format json)
file(READ "${prefix}/include/ftforce/version.hpp" header)
if(NOT header MATCHES "#define FTFORCE_VERSION_STRING \"${VERSION}\"")
  message(FATAL_ERROR "the installed ftforce/version.hpp does not say ${VERSION}")
endif()
