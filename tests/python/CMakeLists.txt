# The engine plugin from Python: the official mujoco bindings of ${DUALHEX_PYTHON} (with
# pytest and numpy) load libdualhex_plugin and the model files, nothing else of the project.
# One ctest test runs the whole pytest module (test_engine_plugin.py; the other modules here
# are tests of their own, below).
add_test(NAME python_engine_plugin
         COMMAND ${DUALHEX_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_engine_plugin.py
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# No .pytest_cache or __pycache__ in the source tree.
set(DUALHEX_PYTHON_TEST_ENV "DUALHEX_PLUGIN_LIB=$<TARGET_FILE:dualhex_plugin>;PYTHONDONTWRITEBYTECODE=1")
if(DUALHEX_SANITIZE)
  # An instrumented plugin in an uninstrumented interpreter: the sanitizer runtimes must be
  # loaded first. The interpreter's own allocations at exit are not ours: no leak check here
  # (the C++ tests keep it).
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE _asan
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE _ubsan
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND DUALHEX_PYTHON_TEST_ENV "LD_PRELOAD=${_asan}:${_ubsan}" "ASAN_OPTIONS=detect_leaks=0")
endif()
set_tests_properties(python_engine_plugin PROPERTIES
                     ENVIRONMENT "${DUALHEX_PYTHON_TEST_ENV}"
                     TIMEOUT 300
                     LABELS python)
# Several vehicles in one model (test_multi_vehicle.py, with examples/three_vehicles.py): the
# same environment; it reuses test_engine_plugin.py's loading and helpers.
add_test(NAME python_multi_vehicle
         COMMAND ${DUALHEX_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_multi_vehicle.py
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python_multi_vehicle PROPERTIES ENVIRONMENT "${DUALHEX_PYTHON_TEST_ENV}" TIMEOUT 300
                     LABELS python)

# The package dualhex (python/dualhex/) with this build tree's extension dualhex._core: the
# API against dualhex-sim (test_api.py) and the paper circle example (test_example_circle.py),
# one ctest test per module. PYTHONPATH and DUALHEX_BUILD_DIR make it this build's package,
# whatever .venv/'s editable install points at. Not under the sanitizers (the extension is not
# built there: CMakeLists.txt).
if(TARGET dualhex_core)
  set(DUALHEX_PACKAGE_TEST_ENV "PYTHONPATH=${DUALHEX_SOURCE_DIR}/python" "DUALHEX_BUILD_DIR=${CMAKE_BINARY_DIR}"
      "DUALHEX_SIM=$<TARGET_FILE:dualhex-sim>" "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg")
  foreach(module api example_circle)
    add_test(NAME python_${module}
             COMMAND ${DUALHEX_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${module}.py
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_${module} PROPERTIES ENVIRONMENT "${DUALHEX_PACKAGE_TEST_ENV}"
                         TIMEOUT 300 LABELS python)
  endforeach()
endif()

# The Gymnasium environments (test_envs.py), their examples (test_examples_envs.py) and the
# interactive viewer (test_viewer.py: scripts/view.sh under Xvfb, and the viewer's flight
# against dualhex-sim's), one ctest test per module. The environments need the engine plugin
# only; the viewer also takes its model, state and reference from the runner through the
# extension dualhex._core, so it runs where that is built (never under the sanitizers, where
# an instrumented plugin inside the GL stack of an uninstrumented interpreter and X server
# would test neither).
set(DUALHEX_GYM_TEST_ENV ${DUALHEX_PYTHON_TEST_ENV} "PYTHONPATH=${DUALHEX_SOURCE_DIR}/python"
    "DUALHEX_BUILD_DIR=${CMAKE_BINARY_DIR}" "MPLBACKEND=Agg")
set(DUALHEX_GYM_TESTS envs examples_envs)
if(TARGET dualhex_core)
  list(APPEND DUALHEX_GYM_TESTS viewer)
  list(APPEND DUALHEX_GYM_TEST_ENV "DUALHEX_SIM=$<TARGET_FILE:dualhex-sim>")
endif()
foreach(module ${DUALHEX_GYM_TESTS})
  add_test(NAME python_${module}
           COMMAND ${DUALHEX_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${module}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_${module} PROPERTIES ENVIRONMENT "${DUALHEX_GYM_TEST_ENV}"
                       TIMEOUT 300 LABELS python)
endforeach()

# Issue 24: the scene's hover keyframe with the official bindings only (test_hover_key.py);
# dualhex.feedforward, the reference feedforward as views into plugin_state (test_feedforward.py);
# and every python/bash/sh sample of README.md and plugin/README.md, run or marked (test_readme_samples.py,
# about 20 s; its samples fly dualhex.run, so only where the extension is built).
add_test(NAME python_hover_key
         COMMAND ${DUALHEX_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_hover_key.py
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python_hover_key PROPERTIES ENVIRONMENT "${DUALHEX_PYTHON_TEST_ENV}" TIMEOUT 120 LABELS python)
# test_integrators.py: the circle under Euler and RK4 against the step-converged flight.
set(DUALHEX_ISSUE24_TESTS feedforward integrators)
if(TARGET dualhex_core)
  list(APPEND DUALHEX_ISSUE24_TESTS readme_samples)
endif()
foreach(module ${DUALHEX_ISSUE24_TESTS})
  add_test(NAME python_${module}
           COMMAND ${DUALHEX_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${module}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_${module} PROPERTIES ENVIRONMENT "${DUALHEX_GYM_TEST_ENV}" TIMEOUT 300 LABELS python)
endforeach()
