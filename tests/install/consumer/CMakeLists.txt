# A project outside dualhex that uses the INSTALLED package (tests/install/install_test.sh
# configures it with CMAKE_PREFIX_PATH=<the install prefix>), as a researcher's would.
cmake_minimum_required(VERSION 3.16)
project(dualhex_consumer LANGUAGES C CXX)

# The version the test expects (the VERSION file); EXACT checks dualhexConfigVersion.cmake.
set(DUALHEX_EXPECTED_VERSION "" CACHE STRING "dualhex version the installed package must report")
find_package(dualhex ${DUALHEX_EXPECTED_VERSION} EXACT REQUIRED)
message(STATUS "dualhex ${dualhex_VERSION} (MuJoCo ${dualhex_MUJOCO_VERSION}): plugin ${dualhex_PLUGIN_LIBRARY}, "
               "models ${dualhex_MODELS_DIR}")

# The plant models alone: Eigen and dualhex::physics, no controller, no MuJoCo.
add_executable(physics_check physics_check.cc)
set_target_properties(physics_check PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_link_libraries(physics_check PRIVATE dualhex::physics)

# The controller alone: Eigen and dualhex::controller (and dualhex::physics), no MuJoCo.
add_executable(allocation_check allocation_check.cc)
set_target_properties(allocation_check PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_link_libraries(allocation_check PRIVATE dualhex::controller)

# A C program that loads the plugin by path into the libmujoco it was built against.
add_executable(hover hover.c)
target_link_libraries(hover PRIVATE dualhex::mujoco m)
target_compile_definitions(hover PRIVATE DUALHEX_PLUGIN_LIBRARY="${dualhex_PLUGIN_LIBRARY}"
                                         DUALHEX_MODELS_DIR="${dualhex_MODELS_DIR}")

# A C++ program that links dualhex::plugin.
add_executable(link_plugin link_plugin.cc)
set_target_properties(link_plugin PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_link_libraries(link_plugin PRIVATE dualhex::plugin)
target_compile_definitions(link_plugin PRIVATE DUALHEX_MODELS_DIR="${dualhex_MODELS_DIR}"
                                               DUALHEX_CONFIG_VERSION="${dualhex_VERSION}")
