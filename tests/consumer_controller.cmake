# tests/consumer_controller.cmake (room: pkg) — the example controller (examples/controller)
# builds against the installed, moved package and runs its 1 kHz loop: the Panda's 6-D
# wrench with joint 4 locked, the optimum every cycle after the fault, zero heap calls over
# the loop, every cycle answered, the time distribution printed.
# Inputs: WORK_DIR (the fixture's), SOURCE_DIR, VERSION.
cmake_minimum_required(VERSION 3.25)  # the policies of the project (CMP0007: lists keep empty entries)
set(prefix "${WORK_DIR}/prefix")
set(build "${WORK_DIR}/controller/build")
file(REMOVE_RECURSE "${WORK_DIR}/controller")
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/controller" -B "${build}"
                        -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                        "-DCMAKE_CXX_FLAGS=-Wall -Wextra -Wpedantic -Werror"
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring examples/controller against the package failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${build}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building examples/controller failed: ${rc}")
endif()
# 3 s of paced 1 kHz cycles, the fault at 1 s.
execute_process(COMMAND "${build}/controller_loop" --cycles 3000 --fault-at 1000
                WORKING_DIRECTORY "${WORK_DIR}/controller" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "controller_loop:\n${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "controller_loop failed (${rc})")
endif()
foreach(expected IN ITEMS "^ftforce ${VERSION} \\(headers ${VERSION}\\)" "heap calls in the loop: 0\n"
                          "before the fault +1000 " "after the fault +2000 " "statuses after the fault: ok [0-9]+")
  if(NOT out MATCHES "${expected}")
    message(FATAL_ERROR "controller_loop's output lacks '${expected}'")
  endif()
endforeach()
