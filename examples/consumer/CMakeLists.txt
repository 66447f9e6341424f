# A project outside the tree that uses an installed ftforce, as a user's would (room: pkg).
# tests/consumer.cmake configures it against an install prefix and runs what it builds.
cmake_minimum_required(VERSION 3.25)
project(ftforce_consumer LANGUAGES CXX)
option(FTFORCE_CONSUMER_SIM "Also use the simulation (find_package(ftforce COMPONENTS sim))" OFF)
if(FTFORCE_CONSUMER_SIM)
  find_package(ftforce 0.1 REQUIRED COMPONENTS sim)
else()
  find_package(ftforce 0.1 REQUIRED)
endif()

# Each program is compiled once (an object library) and linked twice: with the default
# library (shared when the package has it) and with the static one.
function(two_ways name source)
  add_library(${name}_objects OBJECT ${source})
  target_link_libraries(${name}_objects PRIVATE ftforce::ftforce)
  add_executable(${name} $<TARGET_OBJECTS:${name}_objects>)
  target_link_libraries(${name} PRIVATE ftforce::ftforce)
  add_executable(${name}_static $<TARGET_OBJECTS:${name}_objects>)
  target_link_libraries(${name}_static PRIVATE ftforce::ftforce_static)
endfunction()
two_ways(quickstart ../01_quickstart.cpp)  # the README's quickstart
two_ways(robot_files robot_files.cpp)

# A controller plugin, built as a careful plugin author builds one (hidden visibility, one
# exported entry point), against either library.
add_library(plugin_objects OBJECT plugin.cpp)
set_target_properties(plugin_objects PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(plugin_objects PRIVATE ftforce::ftforce)
add_library(plugin_static MODULE $<TARGET_OBJECTS:plugin_objects>)
target_link_libraries(plugin_static PRIVATE ftforce::ftforce_static)
add_library(plugin_shared MODULE $<TARGET_OBJECTS:plugin_objects>)
target_link_libraries(plugin_shared PRIVATE ftforce::ftforce)

if(FTFORCE_CONSUMER_SIM)
  add_executable(sim_available sim_available.cpp)
  target_link_libraries(sim_available PRIVATE ftforce::sim)
endif()
add_executable(plugin_host plugin_host.cpp)
target_link_libraries(plugin_host PRIVATE ${CMAKE_DL_LIBS})
