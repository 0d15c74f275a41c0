# A program outside pbtune's tree that uses an installed pbtune through find_package, as a user's
# project would (tests/install_test.cmake builds and runs it against a temporary install).
cmake_minimum_required(VERSION 3.22)
project(pbtune_consumer LANGUAGES CXX)
find_package(pbtune 0.1 REQUIRED)
add_executable(pbtune_consumer main.cpp)
target_link_libraries(pbtune_consumer PRIVATE pbtune::core pbtune::io)
