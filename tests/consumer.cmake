# ctest script: install the built project into a fresh prefix, configure and build the
# consumer project in examples/consumer with find_package(ftforce), and run it.
# Then runs the installed CLI alone. Inputs: BUILD_DIR, SOURCE_DIR, WORK_DIR.
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/consumer" -B "${WORK_DIR}/build"
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer with find_package(ftforce) failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK_DIR}/build" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed: ${rc}")
endif()
execute_process(COMMAND "${WORK_DIR}/build/quickstart" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer ran but failed: ${rc}")
endif()
if(NOT out MATCHES "optimal +ok")
  message(FATAL_ERROR "the consumer's output lacks the optimal strategy's ok: ${out}")
endif()

# The installed CLI stands alone: from a working folder outside any tree, it reproduces the
# paper and reads a bundled URDF by name from PREFIX/share/ftforce/robots.
set(cli "${WORK_DIR}/prefix/bin/ftforce")
file(MAKE_DIRECTORY "${WORK_DIR}/cwd")
execute_process(COMMAND "${cli}" paper WORKING_DIRECTORY "${WORK_DIR}/cwd" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "44 of 52 printed values reproduced")
  message(FATAL_ERROR "the installed 'ftforce paper' failed (${rc}): ${out}")
endif()
execute_process(COMMAND "${cli}" kinematics --urdf ur-noetic_ur5e.urdf --q 0,-1.2,1.5,0,1.5,0 --format json
                WORKING_DIRECTORY "${WORK_DIR}/cwd" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "\"robot\": \"ur5e_robot\"")
  message(FATAL_ERROR "the installed CLI cannot read the bundled ur-noetic_ur5e.urdf (${rc}): ${err}")
endif()
execute_process(COMMAND "${cli}" robots --format json WORKING_DIRECTORY "${WORK_DIR}/cwd" OUTPUT_VARIABLE out)
if(NOT out MATCHES "\"urdf_folder\": \"${WORK_DIR}/prefix/share/ftforce/robots\"")
  message(FATAL_ERROR "the installed CLI does not use its own share/ftforce/robots: ${out}")
endif()
