# Install.ConsumerBuildsAndRuns: installs pbtune into a fresh prefix inside the build tree,
# builds tests/consumer against it with find_package(pbtune), runs it on a simulate config and
# checks that the steady-state error of every scenario and coordinate is the one `pbtune
# simulate --metrics-json` reports for the same config (the same double, bit for bit), and that
# the installed program draws a plot through its installed plot module.
# Variables: BUILD_DIR, SOURCE_DIR, CLI, CONFIG, CXX_COMPILER, PYTHON, LINK_FLAGS (may be empty).
set(work ${BUILD_DIR}/install_test)
file(REMOVE_RECURSE ${work})
file(MAKE_DIRECTORY ${work})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${work}/prefix)
if(NOT EXISTS ${work}/prefix/lib/cmake/pbtune/pbtuneConfig.cmake AND
   NOT EXISTS ${work}/prefix/lib64/cmake/pbtune/pbtuneConfig.cmake AND
   NOT EXISTS ${work}/prefix/lib/x86_64-linux-gnu/cmake/pbtune/pbtuneConfig.cmake)
  file(GLOB_RECURSE found ${work}/prefix/*pbtuneConfig.cmake)
  if(NOT found)
    message(FATAL_ERROR "the install has no pbtuneConfig.cmake")
  endif()
endif()
run("configuring the consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${work}/build
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${work}/prefix
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} "-DCMAKE_EXE_LINKER_FLAGS=${LINK_FLAGS}")
run("building the consumer" ${CMAKE_COMMAND} --build ${work}/build)
run("the consumer" ${work}/build/pbtune_consumer ${CONFIG})
file(WRITE ${work}/consumer.txt "${out}")
run("pbtune simulate" ${CLI} simulate ${CONFIG} --metrics-json ${work}/metrics.json)
run("comparing" ${PYTHON} -c [=[
import json, sys
consumer = [l.split() for l in open(sys.argv[1]).read().splitlines()]
cli = json.load(open(sys.argv[2]))["scenarios"]
expected = [(s, c["name"], c.get("steady_state_error_rad", c.get("steady_state_error_m")))
            for s, m in cli.items() for c in m["coordinates"]]
got = [(w[0], w[1], float(w[3])) for w in consumer]
if not expected or sorted(got) != sorted(expected):
    sys.exit("consumer %s != pbtune simulate %s" % (got, expected))
print("%d steady-state errors agree, e.g. %s %s e_ss = %.17g" % ((len(got),) + got[0]))
]=] ${work}/consumer.txt ${work}/metrics.json)
message(STATUS "${out}")

# The installed program finds its plot module in <prefix>/<libdir>/pbtune and draws.
file(GLOB_RECURSE installed_module ${work}/prefix/*/pbtune/pbtune_plot_plplot.so)
if(NOT installed_module)
  message(FATAL_ERROR "the install has no pbtune/pbtune_plot_plplot.so")
endif()
run("the installed pbtune --plot" ${work}/prefix/bin/pbtune simulate ${CONFIG}
    -o ${work}/installed.csv --plot ${work}/installed.svg)
if(NOT EXISTS ${work}/installed.svg)
  message(FATAL_ERROR "the installed pbtune wrote no plot")
endif()
message(STATUS "the installed pbtune draws with ${installed_module}")
