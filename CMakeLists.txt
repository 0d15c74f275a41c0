cmake_minimum_required(VERSION 3.22)
project(pbtune VERSION 0.1.0 LANGUAGES CXX)

option(PBTUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PBTUNE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PBTUNE_SANITIZE "Build library, CLI and tests with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(PBTUNE_BUILD_FUZZERS "Build the libFuzzer targets of the loaders (needs clang; see scripts/fuzz.sh)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(PBTUNE_SANITIZE OR PBTUNE_BUILD_FUZZERS)
  # Every target, the library included: a report anywhere ends the run (no recovery).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PBTUNE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PBTUNE_BUILD_FUZZERS needs clang (CXX=clang++; Debian: clang, libclang-rt-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(NLopt 2.7 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)

add_library(pbtune_warnings INTERFACE)
target_compile_options(pbtune_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                 -Wno-sign-conversion)

add_library(pbtune
  src/plant.cpp
  src/controller.cpp
  src/simulator.cpp
  src/metrics.cpp
  src/yaml_reader.cpp
  src/config.cpp
  src/output.cpp
  src/verify.cpp
  src/verify_output.cpp
  src/tune_spec.cpp
  src/cost.cpp
  src/tuner.cpp
  src/tune_output.cpp
  src/filter.cpp
  src/log_reader.cpp
  src/identify.cpp
  src/identify_config.cpp
  src/identify_output.cpp
  src/files.cpp
)
add_library(pbtune::pbtune ALIAS pbtune)
target_include_directories(pbtune PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(pbtune PUBLIC cxx_std_17)
target_compile_definitions(pbtune PUBLIC PBTUNE_VERSION="${PROJECT_VERSION}")
target_link_libraries(pbtune PUBLIC Eigen3::Eigen PRIVATE yaml-cpp nlohmann_json::nlohmann_json
                      tinyxml2::tinyxml2 OpenSSL::Crypto Threads::Threads Ceres::ceres
                      pbtune_warnings)
# Debian ships the C++ build of NLopt (nlopt_cxx) and the C one under the same package name.
if(TARGET NLopt::nlopt_cxx)
  target_link_libraries(pbtune PRIVATE NLopt::nlopt_cxx)
else()
  target_link_libraries(pbtune PRIVATE NLopt::nlopt)
endif()

add_executable(pbtune_cli
  src/cli/main.cpp
  src/cli/simulate_command.cpp
  src/cli/verify_command.cpp
  src/cli/tune_command.cpp
  src/cli/identify_command.cpp
)
set_target_properties(pbtune_cli PROPERTIES OUTPUT_NAME pbtune)
target_link_libraries(pbtune_cli PRIVATE pbtune CLI11::CLI11 nlohmann_json::nlohmann_json
                      pbtune_warnings)

if(PBTUNE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(PBTUNE_TESTS plant controller simulator metrics config verify tune filter identify cli reliability)
  foreach(name IN LISTS PBTUNE_TESTS)
    add_executable(${name}_test tests/${name}_test.cpp)
    target_link_libraries(${name}_test PRIVATE pbtune GTest::gtest_main Ceres::ceres
                          nlohmann_json::nlohmann_json tinyxml2::tinyxml2 pbtune_warnings)
    target_compile_definitions(${name}_test PRIVATE
      PBTUNE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      PBTUNE_CLI="$<TARGET_FILE:pbtune_cli>")
    gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60)
  endforeach()
  add_dependencies(cli_test pbtune_cli)
  add_dependencies(reliability_test pbtune_cli)
endif()

if(PBTUNE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(pbtune_bench bench/main.cpp bench/simulate_bench.cpp bench/tune_bench.cpp
               bench/identify_bench.cpp)
  target_link_libraries(pbtune_bench PRIVATE pbtune benchmark::benchmark pbtune_warnings)
  target_compile_definitions(pbtune_bench PRIVATE PBTUNE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

if(PBTUNE_BUILD_FUZZERS)
  # One libFuzzer program per loader (tests/fuzz/fuzz_common.hpp); scripts/fuzz.sh runs each for
  # a bounded time on the committed corpus.
  foreach(target simulate_config plant tune_spec identify_config gain_file csv_log)
    add_executable(fuzz_${target} tests/fuzz/fuzz_loader.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE PBTUNE_FUZZ_TARGET="${target}")
    target_link_libraries(fuzz_${target} PRIVATE pbtune)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
