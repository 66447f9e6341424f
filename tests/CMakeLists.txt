# The test suite: one GoogleTest executable per area, discovered by ctest.
# KDL is a test-only dependency: an independent oracle for the kinematics.
find_package(GTest REQUIRED)
find_package(orocos_kdl REQUIRED)
include(GoogleTest)

file(GLOB FTFORCE_TEST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/paper/test_*.cpp)
# The benchmark's baseline and inputs (bench/) are checked against ftforce by test_realtime.cpp.
add_executable(ftforce_tests ${FTFORCE_TEST_SOURCES} ${PROJECT_SOURCE_DIR}/bench/baseline.cpp)
target_include_directories(ftforce_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/bench ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(ftforce_tests PRIVATE ftforce ${orocos_kdl_LIBRARIES} GTest::gtest GTest::gtest_main)
target_compile_options(ftforce_tests PRIVATE ${FTFORCE_WARNINGS})
target_compile_definitions(ftforce_tests PRIVATE
  FTFORCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FTFORCE_CLI="$<TARGET_FILE:ftforce_cli>")
add_dependencies(ftforce_tests ftforce_cli)
gtest_discover_tests(ftforce_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# A project outside the tree builds against the installed package (find_package) and runs.
# (Not in the sanitizer build: its static library needs the sanitizer runtime to link.)
if(NOT FTFORCE_SANITIZE)
  add_test(NAME consumer_find_package
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
  set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 900)
endif()
