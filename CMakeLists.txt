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
  src/export.cpp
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
  src/cli/export_command.cpp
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
  add_dependencies(verify_test pbtune_cli)
  # Every number of the README's results and docs/results.md is what pbtune prints now.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME Docs.ResultsMatchWhatPbtunePrints
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/scripts/results.py --check
                   --pbtune $<TARGET_FILE:pbtune_cli>)

  # The export (issue 13): every shipped design is exported as C by the CLI at build time and
  # compiled as strict C99; export_test drives each with the simulator's measurements.
  enable_language(C)
  set(PBTUNE_EXPORT_DESIGNS
    configs/gains/paper_exp1_red configs/gains/paper_exp2_pid configs/gains/tuned_lag
    configs/gains/tuned_pid configs/gains/tuned_pid_antiwindup configs/gains/tuned_satlag
    configs/paper/exp1_blue configs/paper/exp1_red configs/paper/exp2_pid configs/paper/exp2_satlag
    configs/identify/quanser_2dsfj_excitation configs/identify/rotary_axis_excitation
    tests/data/export_pid_clamping tests/data/export_substeps)
  file(GLOB PBTUNE_EXPORT_INPUTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/configs/*/*.yaml
       ${CMAKE_CURRENT_SOURCE_DIR}/tests/data/*.yaml)
  set(PBTUNE_EXPORT_DIR ${CMAKE_CURRENT_BINARY_DIR}/export)
  set(PBTUNE_EXPORT_C)
  foreach(design IN LISTS PBTUNE_EXPORT_DESIGNS)
    get_filename_component(stem ${design} NAME)
    set(out ${PBTUNE_EXPORT_DIR}/${stem})
    add_custom_command(OUTPUT ${out}.h ${out}.c
      COMMAND pbtune_cli export ${CMAKE_CURRENT_SOURCE_DIR}/${design}.yaml --format c -o ${out}.h
      DEPENDS pbtune_cli ${PBTUNE_EXPORT_INPUTS}
      COMMENT "pbtune export ${design}.yaml --format c"
      VERBATIM)
    list(APPEND PBTUNE_EXPORT_C ${out}.c)
  endforeach()
  add_library(pbtune_exported_c STATIC ${PBTUNE_EXPORT_C})
  set_target_properties(pbtune_exported_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                        C_EXTENSIONS OFF)
  target_compile_options(pbtune_exported_c PRIVATE -std=c99 -Wall -Wextra -Werror -Wpedantic
                         -Wshadow -Wconversion)
  target_include_directories(pbtune_exported_c PUBLIC ${PBTUNE_EXPORT_DIR})
  target_link_libraries(pbtune_exported_c PUBLIC m)
  add_executable(export_test tests/export_test.cpp)
  target_link_libraries(export_test PRIVATE pbtune pbtune_exported_c GTest::gtest_main yaml-cpp
                        pbtune_warnings)
  target_compile_definitions(export_test PRIVATE
    PBTUNE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    PBTUNE_CLI="$<TARGET_FILE:pbtune_cli>"
    PBTUNE_C_COMPILER="${CMAKE_C_COMPILER}")
  add_dependencies(export_test pbtune_cli)
  gtest_discover_tests(export_test DISCOVERY_TIMEOUT 60)
endif()

if(PBTUNE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  # The exported C step (issue 13) on synthetic 6-joint coefficients (no 6-DoF plant exists).
  enable_language(C)
  add_executable(pbtune_export_synth bench/export_synth.cpp)
  target_link_libraries(pbtune_export_synth PRIVATE pbtune pbtune_warnings)
  set(PBTUNE_SYNTH_DIR ${CMAKE_CURRENT_BINARY_DIR}/export_synth)
  set(PBTUNE_SYNTH_C)
  set(PBTUNE_SYNTH_OUT)
  foreach(law synth6_lag synth6_satlag synth6_pid synth6_pid_backcalc)
    list(APPEND PBTUNE_SYNTH_C ${PBTUNE_SYNTH_DIR}/${law}.c)
    list(APPEND PBTUNE_SYNTH_OUT ${PBTUNE_SYNTH_DIR}/${law}.c ${PBTUNE_SYNTH_DIR}/${law}.h)
  endforeach()
  add_custom_command(OUTPUT ${PBTUNE_SYNTH_OUT}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PBTUNE_SYNTH_DIR}
    COMMAND pbtune_export_synth ${PBTUNE_SYNTH_DIR}
    DEPENDS pbtune_export_synth
    COMMENT "synthetic 6-joint C exports for the benchmark"
    VERBATIM)
  add_library(pbtune_synth_c STATIC ${PBTUNE_SYNTH_C})
  set_target_properties(pbtune_synth_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                        C_EXTENSIONS OFF)
  target_compile_options(pbtune_synth_c PRIVATE -Wall -Wextra -Werror -Wpedantic)
  target_include_directories(pbtune_synth_c PUBLIC ${PBTUNE_SYNTH_DIR})
  target_link_libraries(pbtune_synth_c PUBLIC m)

  add_executable(pbtune_bench bench/main.cpp bench/simulate_bench.cpp bench/tune_bench.cpp
               bench/identify_bench.cpp bench/export_bench.cpp)
  target_link_libraries(pbtune_bench PRIVATE pbtune pbtune_synth_c benchmark::benchmark
                        pbtune_warnings)
  target_compile_definitions(pbtune_bench PRIVATE PBTUNE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  # Repeated runs of one scenario, for callgrind instruction counts (scripts/performance.sh).
  add_executable(pbtune_simulate_repeat bench/simulate_repeat.cpp)
  target_link_libraries(pbtune_simulate_repeat PRIVATE pbtune pbtune_warnings)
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

# ---- Issue 11: serial-chain (URDF) plants ------------------------------------------------------
# model/serial_chain.hpp and model/chain_plant.hpp are header-only (Eigen). The URDF loader (io
# layer) links urdfdom (values) and tinyxml2 (structure with line numbers); console_bridge is
# urdfdom's logger, silenced by the loader. The tests check the chain dynamics against orocos-kdl
# built from the same URDF with kdl_parser, whose CMake package config is unusable on Debian 12
# (it pulls in ROS 2's ament): find_library / find_path instead.
find_library(PBTUNE_URDFDOM_MODEL urdfdom_model REQUIRED)
find_path(PBTUNE_URDFDOM_INCLUDE urdf_parser/urdf_parser.h REQUIRED)
find_library(PBTUNE_CONSOLE_BRIDGE console_bridge REQUIRED)
add_library(pbtune_io_urdf src/io/urdf_plant.cpp)
add_library(pbtune::io_urdf ALIAS pbtune_io_urdf)
target_include_directories(pbtune_io_urdf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
                           ${PBTUNE_URDFDOM_INCLUDE})
target_link_libraries(pbtune_io_urdf PUBLIC pbtune PRIVATE yaml-cpp tinyxml2::tinyxml2
                      ${PBTUNE_URDFDOM_MODEL} ${PBTUNE_CONSOLE_BRIDGE} pbtune_warnings)
if(PBTUNE_BUILD_TESTS)
  add_executable(serial_chain_test tests/serial_chain_test.cpp)
  target_link_libraries(serial_chain_test PRIVATE pbtune GTest::gtest_main Ceres::ceres
                        pbtune_warnings)
  gtest_discover_tests(serial_chain_test DISCOVERY_TIMEOUT 60)
  find_package(orocos_kdl REQUIRED)
  find_library(PBTUNE_KDL_PARSER kdl_parser REQUIRED)
  find_path(PBTUNE_KDL_PARSER_INCLUDE kdl_parser/kdl_parser.hpp REQUIRED)
  add_executable(urdf_plant_test tests/urdf_plant_test.cpp)
  target_include_directories(urdf_plant_test PRIVATE ${PBTUNE_KDL_PARSER_INCLUDE}
                             ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(urdf_plant_test PRIVATE pbtune_io_urdf pbtune GTest::gtest_main
                        ${PBTUNE_KDL_PARSER} ${orocos_kdl_LIBRARIES} ${PBTUNE_URDFDOM_MODEL}
                        pbtune_warnings)
  target_compile_definitions(urdf_plant_test PRIVATE PBTUNE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(urdf_plant_test DISCOVERY_TIMEOUT 60)
endif()
if(PBTUNE_BUILD_BENCHMARKS)
  # Dynamics of a 6-joint chain (M, C qd, g): issue 11's target is <= 2 us in total.
  add_executable(pbtune_chain_bench bench/chain_bench.cpp)
  target_link_libraries(pbtune_chain_bench PRIVATE pbtune_io_urdf pbtune benchmark::benchmark
                        pbtune_warnings)
  target_compile_definitions(pbtune_chain_bench PRIVATE PBTUNE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
