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
target_link_libraries(ftforce_tests PRIVATE ftforce ftforce_sim ${orocos_kdl_LIBRARIES} GTest::gtest GTest::gtest_main)
target_compile_options(ftforce_tests PRIVATE ${FTFORCE_WARNINGS})
target_compile_definitions(ftforce_tests PRIVATE
  FTFORCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FTFORCE_CLI="$<TARGET_FILE:ftforce_cli>")
add_dependencies(ftforce_tests ftforce_cli)
gtest_discover_tests(ftforce_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# Projects outside the tree build against the installed package and run (consumer_*.cmake):
# one install, moved to another folder, shared by the tests that use it (a fixture).
# (Not in the sanitizer build: its static library needs the sanitizer runtime to link.)
if(NOT FTFORCE_SANITIZE)
  set(consumer_dir ${CMAKE_CURRENT_BINARY_DIR}/consumer)
  find_program(FTFORCE_PKG_CONFIG NAMES pkgconf pkg-config)
  add_test(NAME consumer_install
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${consumer_dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_install.cmake)
  set_tests_properties(consumer_install PROPERTIES TIMEOUT 300 FIXTURES_SETUP ftforce_installed)
  add_test(NAME consumer_find_package
           COMMAND ${CMAKE_COMMAND} -DWORK_DIR=${consumer_dir} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DVERSION=${PROJECT_VERSION} -DSHARED=${FTFORCE_BUILD_SHARED} -DSIM=${FTFORCE_WITH_MUJOCO}
                   -DNM=${CMAKE_NM} -DREADELF=${CMAKE_READELF} -DFALLBACK=${FTFORCE_FALLBACK_ROBOTS_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
  add_test(NAME consumer_controller
           COMMAND ${CMAKE_COMMAND} -DWORK_DIR=${consumer_dir} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_controller.cmake)
  add_test(NAME consumer_pkg_config
           COMMAND ${CMAKE_COMMAND} -DWORK_DIR=${consumer_dir} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DVERSION=${PROJECT_VERSION} -DPKG_CONFIG=${FTFORCE_PKG_CONFIG} -DCXX=${CMAKE_CXX_COMPILER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_pkgconfig.cmake)
  set_tests_properties(consumer_find_package consumer_controller consumer_pkg_config PROPERTIES
                       TIMEOUT 900 FIXTURES_REQUIRED ftforce_installed)
  if(NOT FTFORCE_PKG_CONFIG)
    message(FATAL_ERROR "the tests need pkg-config (Debian: pkgconf)")
  endif()
endif()
