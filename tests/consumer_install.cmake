# tests/consumer_install.cmake (room: pkg) — the fixture of the consumer tests: installs the
# build into a staging prefix, then MOVES it (the installed package must not know where it
# was put), and checks that nothing installed names a path of this machine: the CMake
# package files and the pkg-config file carry no absolute path (no build or source folder,
# no staging prefix, no /usr/lib/.../libmujoco.so), only paths relative to themselves.
# Inputs: BUILD_DIR, SOURCE_DIR, WORK_DIR. Leaves the package in WORK_DIR/prefix.
cmake_minimum_required(VERSION 3.25)  # the policies of the project (CMP0007: lists keep empty entries)
file(REMOVE_RECURSE "${WORK_DIR}")
set(staging "${WORK_DIR}/staging")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${staging}" RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
file(RENAME "${staging}" "${WORK_DIR}/prefix")
set(prefix "${WORK_DIR}/prefix")

file(GLOB cmake_files "${prefix}/lib/cmake/ftforce/*.cmake")
file(GLOB pc_files "${prefix}/lib/pkgconfig/*.pc")
list(LENGTH cmake_files count)
if(count LESS 4 OR NOT pc_files)
  message(FATAL_ERROR "the install lacks the CMake package or the pkg-config file: ${cmake_files} ${pc_files}")
endif()
foreach(file IN LISTS cmake_files pc_files)
  file(STRINGS "${file}" lines)
  foreach(line IN LISTS lines)
    if(line MATCHES "^[ \t]*#")
      continue()  # comments may say anything
    endif()
    foreach(path IN ITEMS "${staging}" "${BUILD_DIR}" "${SOURCE_DIR}")
      string(FIND "${line}" "${path}" at)
      if(NOT at EQUAL -1)
        message(FATAL_ERROR "${file} names a path of the building machine (${path}): ${line}")
      endif()
    endforeach()
    # An absolute path in a quoted string or a list: "/x or ;/x (the generated files' own
    # "/" joins such as "${_IMPORT_PREFIX}/lib" start with a variable, not with /).
    if(line MATCHES "(\"|;|=|: )/[A-Za-z]")
      message(FATAL_ERROR "${file} names an absolute path: ${line}")
    endif()
  endforeach()
endforeach()
message(STATUS "installed and moved to ${prefix}; ${count} CMake package files and the pkg-config file name no absolute path")
