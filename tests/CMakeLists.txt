# Unit and scenario tests, run by ctest (scripts/test.sh).
function(dualhex_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${DUALHEX_TEST_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE DUALHEX_SOURCE_DIR="${DUALHEX_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# The plant models' tests see Eigen and physics/ only: if a physics header ever includes
# MuJoCo or the controller, these targets stop compiling (the include paths are not there).
set(DUALHEX_TEST_LIBS dualhex_physics)
dualhex_add_test(wind_test wind_test.cc)
dualhex_add_test(aero_fast_path_test aero_fast_path_test.cc)

# The controller's tests see Eigen, physics/ and the controller only: if a controller header
# ever includes MuJoCo, this target stops compiling (the include path is not there).
set(DUALHEX_TEST_LIBS dualhex_controller)
dualhex_add_test(controller_test controller_test.cc)
dualhex_add_test(estimator_test estimator_test.cc)
dualhex_add_test(controller_alloc_test controller_alloc_test.cc)
dualhex_add_test(aerodynamics_test aerodynamics_test.cc)
dualhex_add_test(observer_test observer_test.cc)

# Issue 24 item 9: no MuJoCo include anywhere in physics/ or controller/, and physics/ includes
# nothing of the layers above it (the link interface: scripts/cmake/dualhex_layers.cmake).
add_test(NAME layer_boundary_check
         COMMAND ${CMAKE_COMMAND} -DROOT=${DUALHEX_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layer_boundary_check.cmake)

set(DUALHEX_TEST_LIBS dualhex_plugin mujoco::mujoco Eigen3::Eigen)
dualhex_add_test(model_test model_test.cc)
dualhex_add_test(plugin_test plugin_test.cc)
# Issue 24 item 8: the disabled-passive warning, arrow groups.
dualhex_add_test(plugin_warnings_test plugin_warnings_test.cc)
dualhex_add_test(body_wrenches_test body_wrenches_test.cc)
dualhex_add_test(sensor_test sensor_test.cc)
# Issue 15: the sensor models against their datasheet figures and MuJoCo's own sensors.
dualhex_add_test(sensor_statistics_test sensor_statistics_test.cc)
dualhex_add_test(propulsion_test propulsion_test.cc)
# Issue 15: the frame torques and the joint correction against MuJoCo's universal joints.
dualhex_add_test(joint_correction_test joint_correction_test.cc)

set(DUALHEX_TEST_LIBS dualhex_runner)
dualhex_add_test(scenario_parser_test scenario_parser_test.cc)

# The renderer is tested through its executable (as a user runs it), against dualhex-sim.
dualhex_add_test(render_test render_test.cc)
target_compile_definitions(render_test PRIVATE DUALHEX_RENDER_BIN="$<TARGET_FILE:dualhex-render>"
                                               DUALHEX_SIM_BIN="$<TARGET_FILE:dualhex-sim>")
add_dependencies(render_test dualhex-render dualhex-sim)

# Scenario regression runs: every scenario in scenarios/ flown on the nominal and on the
# imperfect vehicle (plugin/README.md), each a ctest test that passes when dualhex-sim
# exits 0 (every expectation of the scenario holds).
file(GLOB DUALHEX_SCENARIOS RELATIVE ${DUALHEX_SOURCE_DIR}/scenarios ${DUALHEX_SOURCE_DIR}/scenarios/*.xml)
foreach(file ${DUALHEX_SCENARIOS})
  get_filename_component(name ${file} NAME_WE)
  foreach(variant nominal imperfect)
    add_test(NAME scenario.${name}.${variant}
      COMMAND dualhex-sim run ${DUALHEX_SOURCE_DIR}/scenarios/${file}
              --out ${CMAKE_BINARY_DIR}/scenario_runs/${name}.${variant} --vehicle ${variant} --quiet)
    set_tests_properties(scenario.${name}.${variant} PROPERTIES TIMEOUT 300 LABELS scenario)
  endforeach()
endforeach()

# Issue 15: each controller feature off in turn must fail its named scenario
# (tests/ablation_test.sh prints the table the README gives).
add_test(NAME ablation COMMAND bash ${DUALHEX_SOURCE_DIR}/tests/ablation_test.sh $<TARGET_FILE:dualhex-sim>
                               ${CMAKE_BINARY_DIR}/ablation_runs)
set_tests_properties(ablation PROPERTIES TIMEOUT 600 LABELS scenario)

set(DUALHEX_TEST_LIBS dualhex_runner)
dualhex_add_test(batch_test batch_test.cc)

# The executables as users run them.
set(DUALHEX_TEST_LIBS nlohmann_json::nlohmann_json)
dualhex_add_test(cli_test cli_test.cc)
target_compile_definitions(cli_test PRIVATE DUALHEX_RENDER_BIN="$<TARGET_FILE:dualhex-render>"
                                            DUALHEX_SIM_BIN="$<TARGET_FILE:dualhex-sim>")
add_dependencies(cli_test dualhex-render dualhex-sim)

# The plot scripts on a short flight and a 3-run sweep: PNGs exist, are non-empty and have
# the expected size (tests/plot_test.sh; the .venv/ interpreter with matplotlib).
add_test(NAME plot_scripts COMMAND bash ${DUALHEX_SOURCE_DIR}/tests/plot_test.sh $<TARGET_FILE:dualhex-sim>)
set_tests_properties(plot_scripts PROPERTIES TIMEOUT 180 LABELS plot)

# scripts/slurm_submit.sh against a private one-node Slurm on localhost (munge, slurmctld,
# slurmd; tests/slurm/slurm_test.sh). Exit 77 (skipped) when Slurm cannot be installed.
add_test(NAME slurm_sweep COMMAND bash ${DUALHEX_SOURCE_DIR}/tests/slurm/slurm_test.sh $<TARGET_FILE:dualhex-sim>)
set_tests_properties(slurm_sweep PROPERTIES TIMEOUT 300 LABELS slurm SKIP_RETURN_CODE 77)

set(DUALHEX_TEST_LIBS dualhex_runner)
dualhex_add_test(simulation_test simulation_test.cc)
dualhex_add_test(simulation_fast_path_test simulation_fast_path_test.cc)

# Issue 8: power model, general allocation, the fixed-tilt comparison vehicles.
set(DUALHEX_TEST_LIBS dualhex_efficiency)
dualhex_add_test(efficiency_test efficiency_test.cc)

# A one-second smoke run of the benchmark program (timings are never asserted).
add_test(NAME bench_smoke COMMAND dualhex-bench --benchmark_min_time=0.01
         "--benchmark_filter=^BM_(BareStep|ClosedLoop|ControllerStep|LoadModel)")
set_tests_properties(bench_smoke PROPERTIES TIMEOUT 120 LABELS bench)

# Issue 18: cmake --install of this build tree into a temporary prefix, then a project outside
# dualhex (tests/install/consumer/) finds the package, links the controller and the plugin and
# hovers from C; the installed dualhex-sim runs from outside the repository
# (tests/install/install_test.sh). Not under DUALHEX_SANITIZE (scripts/test.sh --sanitize):
# the installed archive and plugin are instrumented, and an outside project built without
# -fsanitize can neither link the one nor load the other; the install rules are the same.
if(NOT DUALHEX_SANITIZE)
  add_test(NAME install_consumer
           COMMAND bash ${DUALHEX_SOURCE_DIR}/tests/install/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_COMMAND}
                   ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER})
  set_tests_properties(install_consumer PROPERTIES TIMEOUT 300 LABELS install)
endif()
# Issue 18: the Python wheel (pyproject.toml) built from this checkout with DUALHEX_PYTHON's
# build requirements, installed into a fresh virtual environment, flown from outside the
# repository (tests/install/wheel_test.sh). It compiles the extension and what it links with
# two jobs (CMake folder BUILD/python_wheel/, kept): PROCESSORS 2. Where the build tree has the
# extension, and not under DUALHEX_SANITIZE (neither is built there: CMakeLists.txt).
if(TARGET dualhex_core)
  add_test(NAME python_wheel
           COMMAND bash ${DUALHEX_SOURCE_DIR}/tests/install/wheel_test.sh ${CMAKE_BINARY_DIR} ${DUALHEX_PYTHON}
                   $<TARGET_FILE:dualhex-sim>)
  set_tests_properties(python_wheel PROPERTIES TIMEOUT 600 PROCESSORS 2 LABELS install)
endif()
add_subdirectory(python)
