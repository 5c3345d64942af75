# The engine plugin from Python: the official mujoco bindings of ${DUALHEX_PYTHON} (with
# pytest and numpy) load libdualhex_plugin and the model files, nothing else of the project.
# One ctest test runs the whole pytest module (test_engine_plugin.py).
add_test(NAME python_engine_plugin
         COMMAND ${DUALHEX_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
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
