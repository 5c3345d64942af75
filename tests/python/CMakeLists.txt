# The engine plugin from Python: the official mujoco bindings of ${DUALHEX_PYTHON} (with
# pytest and numpy) load libdualhex_plugin and the model files, nothing else of the project.
# One ctest test runs the whole pytest module (test_engine_plugin.py).
add_test(NAME python_engine_plugin
         COMMAND ${DUALHEX_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# No .pytest_cache or __pycache__ in the source tree.
set_tests_properties(python_engine_plugin PROPERTIES
                     ENVIRONMENT "DUALHEX_PLUGIN_LIB=$<TARGET_FILE:dualhex_plugin>;PYTHONDONTWRITEBYTECODE=1"
                     TIMEOUT 300
                     LABELS python)
