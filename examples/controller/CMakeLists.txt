# examples/controller — a 1 kHz control loop against the installed ftforce (room: pkg).
# Build it as a controller's package would:
#   cmake -S examples/controller -B build-controller -DCMAKE_PREFIX_PATH=<ftforce's prefix>
#   cmake --build build-controller && build-controller/controller_loop
# tests/consumer.cmake builds and runs it against the package the build installs.
cmake_minimum_required(VERSION 3.25)
project(ftforce_controller_example LANGUAGES CXX)
find_package(ftforce 0.1 REQUIRED)
add_executable(controller_loop controller_loop.cpp)
# ftforce::ftforce: the shared library when the package has it (ftforce::ftforce_static links
# the archive instead; the loop is the same).
target_link_libraries(controller_loop PRIVATE ftforce::ftforce)
