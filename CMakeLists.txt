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

# ---- Libraries, one per layer (include/pbtune/<layer>/, src/<layer>/) ----
# pbtune_core      model (plant, friction), control, sim (simulator, metrics), verify: Eigen only
# pbtune_tune      tune (cost, tuner, tune spec) on the core; NLopt private
# pbtune_identify  identify (filter, log preparation, Ceres fits) on the core; Ceres private
# pbtune_export    export (C, ros2_control, MATLAB) on the core
# pbtune_io        files <-> plain structs (YAML, CSV, JSON, JUnit XML, SHA-256) for every layer;
#                  nlohmann_json public (the writers' headers return nlohmann::json documents);
#                  yaml-cpp, tinyxml2 and OpenSSL private (no other third-party type in a header)
# pbtune           INTERFACE umbrella that links them all
set(PBTUNE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
add_library(pbtune_warnings INTERFACE)
target_compile_options(pbtune_warnings INTERFACE ${PBTUNE_WARNINGS})

function(pbtune_add_layer name alias)
  add_library(${name} ${ARGN})
  add_library(pbtune::${alias} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${alias})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(${name} PUBLIC cxx_std_17)
  # The warnings as flags, not through pbtune_warnings, so that the export names no build target.
  target_compile_options(${name} PRIVATE ${PBTUNE_WARNINGS})
endfunction()

pbtune_add_layer(pbtune_core core
  src/model/plant.cpp
  src/model/equilibrium.cpp
  src/model/chain_kernel.cpp
  src/model/gravity_bound.cpp
  src/control/controller.cpp
  src/control/compensation.cpp
  src/sim/simulator.cpp
  src/sim/metrics.cpp
  src/verify/verify.cpp
  src/verify/verify_energy.cpp
  src/verify/verify_conditions.cpp
  src/verify/verify_regime.cpp
  src/verify/verify_loop.cpp
  src/sim/linearise.cpp
  src/sim/loop_stability.cpp
)
target_compile_definitions(pbtune_core PUBLIC PBTUNE_VERSION="${PROJECT_VERSION}")
target_link_libraries(pbtune_core PUBLIC Eigen3::Eigen)

pbtune_add_layer(pbtune_tune tune
  src/tune/tune_spec.cpp
  src/tune/cost.cpp
  src/tune/tuner.cpp
)
target_link_libraries(pbtune_tune PUBLIC pbtune_core PRIVATE Threads::Threads)
# Debian ships the C++ build of NLopt (nlopt_cxx) and the C one under the same package name.
if(TARGET NLopt::nlopt_cxx)
  target_link_libraries(pbtune_tune PRIVATE NLopt::nlopt_cxx)
  set(PBTUNE_NLOPT_TARGET NLopt::nlopt_cxx)
else()
  target_link_libraries(pbtune_tune PRIVATE NLopt::nlopt)
  set(PBTUNE_NLOPT_TARGET NLopt::nlopt)
endif()

pbtune_add_layer(pbtune_identify identify
  src/identify/filter.cpp
  src/identify/prepare_log.cpp
  src/identify/identify.cpp
  src/identify/options.cpp
  src/identify/friction_map.cpp
  src/identify/chain_parameters.cpp
)
target_link_libraries(pbtune_identify PUBLIC pbtune_core PRIVATE Ceres::ceres)

pbtune_add_layer(pbtune_export export
  src/export/export.cpp
  src/export/export_text.cpp
  src/export/export_c.cpp
  src/export/export_ros2.cpp
  src/export/export_matlab.cpp
)
target_link_libraries(pbtune_export PUBLIC pbtune_core)
# The saturated law's tanh, sinh and asinh (src/control/law_math.h) are compiled into the
# simulator and written verbatim into every saturated-lag C export: one text, so both agree to
# the bit. The exporter gets it as a string literal, regenerated when the header changes.
set(PBTUNE_LAW_MATH ${CMAKE_CURRENT_SOURCE_DIR}/src/control/law_math.h)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PBTUNE_LAW_MATH})
file(READ ${PBTUNE_LAW_MATH} PBTUNE_LAW_MATH_TEXT)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/law_math_text.inc.tmp
     "R\"pbtune_law_math(${PBTUNE_LAW_MATH_TEXT})pbtune_law_math\"\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/generated/law_math_text.inc.tmp
               ${CMAKE_CURRENT_BINARY_DIR}/generated/law_math_text.inc COPYONLY)
target_include_directories(pbtune_export PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

pbtune_add_layer(pbtune_analyze analyze
  src/analyze/analyze.cpp
)
target_link_libraries(pbtune_analyze PUBLIC pbtune_core)

pbtune_add_layer(pbtune_io io
  src/io/files.cpp
  src/io/yaml_reader.cpp
  src/io/config.cpp
  src/io/tune_spec_loader.cpp
  src/io/identify_config.cpp
  src/io/log_reader.cpp
  src/io/simulate_output.cpp
  src/io/verify_output.cpp
  src/io/tune_output.cpp
  src/io/identify_output.cpp
  src/io/friction_map_reader.cpp
  src/io/friction_map_output.cpp
  src/io/analyze_output.cpp
  src/io/urdf_plant.cpp
  src/io/robot_plant.cpp
)
# URDF plants (io/urdf_plant.hpp, io/robot_plant.hpp): every plant loader accepts an overlay, so
# urdfdom (values) and console_bridge (its logger, silenced by the loader) are io's. urdfdom's
# CMake config is not used (Debian 12's pulls in more than the library): find_library.
find_library(PBTUNE_URDFDOM_MODEL urdfdom_model REQUIRED)
find_path(PBTUNE_URDFDOM_INCLUDE urdf_parser/urdf_parser.h REQUIRED)
find_library(PBTUNE_CONSOLE_BRIDGE console_bridge REQUIRED)
target_include_directories(pbtune_io PRIVATE ${PBTUNE_URDFDOM_INCLUDE})
target_link_libraries(pbtune_io PUBLIC pbtune_core pbtune_tune pbtune_identify pbtune_analyze
                      nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp tinyxml2::tinyxml2
                      OpenSSL::Crypto ${PBTUNE_URDFDOM_MODEL} ${PBTUNE_CONSOLE_BRIDGE})

add_library(pbtune INTERFACE)
add_library(pbtune::pbtune ALIAS pbtune)
target_link_libraries(pbtune INTERFACE pbtune_core pbtune_tune pbtune_identify pbtune_export
                      pbtune_analyze pbtune_io)

# pbtune_plot: figures as plain structs and the loader of the plot module (not installed: the
# CLI's); no PLplot. The module pbtune_plot_plplot.so draws them with PLplot and is loaded with
# dlopen only when a command draws (src/plot/plot_module.hpp), so that pbtune runs without PLplot.
# It is built next to the executable and installed in <libdir>/pbtune. PLplot's own CMake config
# is broken on Debian 12 (it imports libtclmatrix): pkg-config. Its output drivers load at run
# time from drvdir, checked before any work (src/plot/plot_loader.cpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)
pkg_get_variable(PBTUNE_PLPLOT_DRV_DIR plplot drvdir)
include(GNUInstallDirs)
pbtune_add_layer(pbtune_plot plot
  src/plot/plot_loader.cpp
  src/plot/figures.cpp
)
target_link_libraries(pbtune_plot PUBLIC pbtune_core pbtune_analyze pbtune_identify pbtune_io
                      PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(pbtune_plot PRIVATE PBTUNE_PLPLOT_DRV_DIR="${PBTUNE_PLPLOT_DRV_DIR}"
                           PBTUNE_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
add_library(pbtune_plot_plplot MODULE src/plot/plot.cpp)
set_target_properties(pbtune_plot_plplot PROPERTIES PREFIX "" OUTPUT_NAME pbtune_plot_plplot
                      SUFFIX ".so" CXX_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(pbtune_plot_plplot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                           ${CMAKE_CURRENT_SOURCE_DIR}/src/plot)
target_compile_features(pbtune_plot_plplot PRIVATE cxx_std_17)
target_compile_options(pbtune_plot_plplot PRIVATE ${PBTUNE_WARNINGS})
target_link_libraries(pbtune_plot_plplot PRIVATE PkgConfig::PLPLOT)

add_executable(pbtune_cli
  src/cli/main.cpp
  src/cli/simulate_command.cpp
  src/cli/verify_command.cpp
  src/cli/tune_command.cpp
  src/cli/identify_command.cpp
  src/cli/export_command.cpp
  src/cli/analyze_command.cpp
  src/cli/report_command.cpp
)
set_target_properties(pbtune_cli PROPERTIES OUTPUT_NAME pbtune)
target_link_libraries(pbtune_cli PRIVATE pbtune pbtune_plot CLI11::CLI11 nlohmann_json::nlohmann_json
                      pbtune_warnings)
add_dependencies(pbtune_cli pbtune_plot_plplot)  # loaded at run time, built with it

# ---- Install and export: find_package(pbtune) from a prefix gives pbtune::core, ... ----
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(PBTUNE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pbtune)
install(TARGETS pbtune_core pbtune_tune pbtune_identify pbtune_export pbtune_analyze pbtune_io pbtune
        EXPORT pbtuneTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS pbtune_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS pbtune_plot_plplot LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/pbtune)
install(DIRECTORY include/pbtune DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT pbtuneTargets NAMESPACE pbtune:: DESTINATION ${PBTUNE_CMAKE_DIR})
export(EXPORT pbtuneTargets NAMESPACE pbtune:: FILE ${CMAKE_CURRENT_BINARY_DIR}/pbtuneTargets.cmake)
configure_package_config_file(cmake/pbtuneConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pbtuneConfig.cmake INSTALL_DESTINATION ${PBTUNE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pbtuneConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pbtuneConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/pbtuneConfigVersion.cmake
        DESTINATION ${PBTUNE_CMAKE_DIR})

if(PBTUNE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # pbtune_test(<name> LABEL <layer> LIBS <targets...> [CLI]): tests/<name>_test.cpp, linked to
  # what it tests; CLI when it runs the pbtune program (then it is built first).
  function(pbtune_test name)
    cmake_parse_arguments(T "CLI" "LABEL" "LIBS" ${ARGN})
    add_executable(${name}_test tests/${name}_test.cpp)
    target_link_libraries(${name}_test PRIVATE ${T_LIBS} GTest::gtest_main pbtune_warnings)
    target_compile_definitions(${name}_test PRIVATE PBTUNE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    if(T_CLI)
      target_compile_definitions(${name}_test PRIVATE PBTUNE_CLI="$<TARGET_FILE:pbtune_cli>")
      add_dependencies(${name}_test pbtune_cli)
    endif()
    gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABEL}")
  endfunction()
  pbtune_test(plant LABEL model LIBS pbtune_core Ceres::ceres)
  pbtune_test(controller LABEL control LIBS pbtune_core)
  target_include_directories(controller_test PRIVATE src)  # control/law_math.h
  pbtune_test(simulator LABEL sim LIBS pbtune_core pbtune_io)
  pbtune_test(compensation LABEL control LIBS pbtune_core pbtune_io)
  pbtune_test(sim_reference LABEL sim LIBS pbtune_core pbtune_io)
  pbtune_test(ideal_step_study LABEL sim LIBS pbtune_core pbtune_io)
  pbtune_test(metrics LABEL sim LIBS pbtune_core)
  pbtune_test(config LABEL io LIBS pbtune_io)
  pbtune_test(verify LABEL verify LIBS pbtune_core pbtune_io tinyxml2::tinyxml2
              nlohmann_json::nlohmann_json CLI)
  pbtune_test(verify_chain LABEL verify LIBS pbtune_core pbtune_io)
  pbtune_test(tune LABEL tune LIBS pbtune_tune pbtune_io nlohmann_json::nlohmann_json CLI)
  pbtune_test(tune_chain LABEL tune LIBS pbtune_tune pbtune_io)
  pbtune_test(filter LABEL identify LIBS pbtune_identify)
  pbtune_test(identify LABEL identify LIBS pbtune_identify pbtune_io)
  pbtune_test(friction_map LABEL identify LIBS pbtune_identify pbtune_io CLI)
  pbtune_test(identify_setup LABEL identify LIBS pbtune_identify pbtune_io)
  pbtune_test(identify_chain LABEL identify LIBS pbtune_identify pbtune_io Ceres::ceres)
  pbtune_test(cli LABEL cli LIBS pbtune_io nlohmann_json::nlohmann_json CLI)
  pbtune_test(reliability LABEL cli LIBS pbtune_io pbtune_tune pbtune_identify CLI)
  pbtune_test(analyze LABEL analyze LIBS pbtune_analyze pbtune_io nlohmann_json::nlohmann_json CLI)
  pbtune_test(plot LABEL plot LIBS pbtune_plot pbtune_io tinyxml2::tinyxml2 CLI)
  # Every number of the README's results and docs/results.md is what pbtune prints now.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME Docs.ResultsMatchWhatPbtunePrints
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/scripts/results.py --check
                   --pbtune $<TARGET_FILE:pbtune_cli>)
  set_tests_properties(Docs.ResultsMatchWhatPbtunePrints PROPERTIES LABELS "docs;slow")
  # The tree is formatted by .clang-format (scripts/format.sh rewrites it; this lists the files).
  find_program(PBTUNE_CLANG_FORMAT clang-format)
  if(PBTUNE_CLANG_FORMAT)
    add_test(NAME Format.SourcesMatchClangFormat
             COMMAND ${CMAKE_COMMAND} -E env CLANG_FORMAT=${PBTUNE_CLANG_FORMAT}
                     bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/format.sh --check)
    set_tests_properties(Format.SourcesMatchClangFormat PROPERTIES LABELS "format")
  endif()
  # The install tree works for a project outside this one (tests/install_test.cmake).
  add_test(NAME Install.ConsumerBuildsAndRuns
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_CURRENT_BINARY_DIR}
                   -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DCLI=$<TARGET_FILE:pbtune_cli>
                   -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/configs/paper/exp1_red.yaml
                   -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DPYTHON=${Python3_EXECUTABLE}
                   "-DLINK_FLAGS=$<$<BOOL:${PBTUNE_SANITIZE}>:-fsanitize=address,undefined>"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_test.cmake)
  set_tests_properties(Install.ConsumerBuildsAndRuns PROPERTIES LABELS "install;slow" TIMEOUT 300)

  # The export: every shipped design is exported as C by the CLI at build time and
  # compiled as strict C99; export_test drives each with the simulator's measurements.
  enable_language(C)
  set(PBTUNE_EXPORT_DESIGNS
    configs/gains/paper_exp1_red configs/gains/paper_exp2_pid configs/gains/tuned_lag
    configs/gains/tuned_pid configs/gains/tuned_pid_antiwindup configs/gains/tuned_satlag
    configs/gains/pelican_satlag configs/gains/puma560_satlag
    configs/simulate/pelican_step configs/simulate/puma560_step
    configs/gains/pelican_satlag_tuned configs/gains/puma560_satlag_tuned
    configs/simulate/pelican_tuned configs/simulate/puma560_tuned
    configs/paper/exp1_blue configs/paper/exp1_red configs/paper/exp2_pid configs/paper/exp2_satlag
    configs/identify/quanser_2dsfj_excitation configs/identify/rotary_axis_excitation
    configs/identify/pelican_excitation configs/identify/puma560_excitation
    tests/data/export_pid_clamping tests/data/export_substeps tests/data/export_compensated
    tests/data/export_pid_compensated_back tests/data/export_pid_compensated_clamp)
  file(GLOB PBTUNE_EXPORT_INPUTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/configs/*/*.yaml
       ${CMAKE_CURRENT_SOURCE_DIR}/configs/robots/*.urdf ${CMAKE_CURRENT_SOURCE_DIR}/tests/data/*.yaml)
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
  target_link_libraries(export_test PRIVATE pbtune_export pbtune_io pbtune_exported_c
                        GTest::gtest_main yaml-cpp pbtune_warnings)
  target_compile_definitions(export_test PRIVATE
    PBTUNE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    PBTUNE_CLI="$<TARGET_FILE:pbtune_cli>"
    PBTUNE_C_COMPILER="${CMAKE_C_COMPILER}")
  add_dependencies(export_test pbtune_cli)
  gtest_discover_tests(export_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS export)
  # Labels of single tests (slow ones), applied after the discovered tests are defined.
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
               ${CMAKE_CURRENT_SOURCE_DIR}/tests/slow_tests.cmake)
endif()

if(PBTUNE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  # The exported C step on synthetic 6-joint coefficients (no 6-DoF plant exists).
  enable_language(C)
  add_executable(pbtune_export_synth bench/export_synth.cpp)
  target_link_libraries(pbtune_export_synth PRIVATE pbtune pbtune_warnings)
  set(PBTUNE_SYNTH_DIR ${CMAKE_CURRENT_BINARY_DIR}/export_synth)
  set(PBTUNE_SYNTH_C)
  set(PBTUNE_SYNTH_OUT)
  foreach(law synth6_lag synth6_satlag synth6_pid synth6_pid_clamping synth6_pid_backcalc)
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
               bench/identify_bench.cpp bench/export_bench.cpp bench/analyze_bench.cpp
               bench/reference_loop_bench.cpp)
  target_link_libraries(pbtune_bench PRIVATE pbtune pbtune_synth_c benchmark::benchmark
                        pbtune_warnings)
  target_compile_definitions(pbtune_bench PRIVATE PBTUNE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                             PBTUNE_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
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

# ---- Serial-chain (URDF) plants ----------------------------------------------------------------
# model/serial_chain.hpp and model/chain_plant.hpp are header-only (Eigen). The URDF loader (in
# pbtune_io) reads urdfdom (values) and tinyxml2 (structure with line numbers). The tests check the chain dynamics against orocos-kdl built from the same URDF with
# kdl_parser, whose CMake package config is unusable on Debian 12 (it pulls in ROS 2's ament):
# find_library / find_path instead. The loader itself is part of pbtune_io (every plant loader
# accepts an overlay); pbtune_io_urdf is the name its tests and benchmark link.
add_library(pbtune_io_urdf INTERFACE)
target_link_libraries(pbtune_io_urdf INTERFACE pbtune_io)
if(PBTUNE_BUILD_TESTS)
  pbtune_test(serial_chain LABEL model LIBS pbtune_core Ceres::ceres)
  pbtune_test(gravity_bound LABEL model LIBS pbtune_core pbtune_io)
  find_package(orocos_kdl REQUIRED)
  find_library(PBTUNE_KDL_PARSER kdl_parser REQUIRED)
  find_path(PBTUNE_KDL_PARSER_INCLUDE kdl_parser/kdl_parser.hpp REQUIRED)
  pbtune_test(urdf_plant LABEL io LIBS pbtune_io_urdf pbtune_io ${PBTUNE_KDL_PARSER} ${orocos_kdl_LIBRARIES}
              ${PBTUNE_URDFDOM_MODEL})
  target_include_directories(urdf_plant_test PRIVATE ${PBTUNE_KDL_PARSER_INCLUDE} ${orocos_kdl_INCLUDE_DIRS})
  pbtune_test(robot_plant LABEL io LIBS pbtune_io Ceres::ceres CLI)
  # The shipped robots through simulate, verify and analyze (configs/simulate/, configs/gains/).
  pbtune_test(robots_cli LABEL cli LIBS pbtune_io nlohmann_json::nlohmann_json CLI)
  # The shipped robots' simulate runs against trajectories stored before the chain's speed work.
  pbtune_test(chain_reference LABEL sim LIBS pbtune_core pbtune_io)
  pbtune_test(chain_kernel LABEL model LIBS pbtune_core pbtune_io)
endif()
if(PBTUNE_BUILD_BENCHMARKS)
  # Dynamics of a 6-joint chain (M, C qd, g): the target is <= 2 us in total.
  add_executable(pbtune_chain_bench bench/chain_bench.cpp)
  target_link_libraries(pbtune_chain_bench PRIVATE pbtune_io_urdf benchmark::benchmark pbtune_warnings)
  target_compile_definitions(pbtune_chain_bench PRIVATE PBTUNE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  # Repeated calls for callgrind instruction counts (docs/performance.md, "Chain dynamics").
  add_executable(pbtune_chain_repeat bench/chain_repeat.cpp)
  target_link_libraries(pbtune_chain_repeat PRIVATE pbtune_io_urdf pbtune_warnings)
  # One 10 s rig-like run of the shipped PUMA 560 (9 coordinates) at 1 kHz: the target is <= 20 ms.
  add_executable(pbtune_robot_bench bench/robot_bench.cpp)
  target_link_libraries(pbtune_robot_bench PRIVATE pbtune benchmark::benchmark pbtune_warnings)
  target_compile_definitions(pbtune_robot_bench PRIVATE PBTUNE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
