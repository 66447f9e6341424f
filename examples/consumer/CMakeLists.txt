# A project outside the tree that uses an installed ftforce, as a user's would.
cmake_minimum_required(VERSION 3.25)
project(ftforce_consumer LANGUAGES CXX)
find_package(ftforce 0.1 REQUIRED)
add_executable(quickstart ../01_quickstart.cpp)
target_link_libraries(quickstart PRIVATE ftforce::ftforce)
