# dualhex: simulator and controller of the dual-frame hexacopter.
# Layers (dependencies point one way): physics (the plant models, Eigen only) <- controller
# (Eigen only) <- plugin (MuJoCo) <- apps; scripts/cmake/dualhex_layers.cmake checks it.
cmake_minimum_required(VERSION 3.16)
# The one version number of the project: VERSION at the root (CMake, dualhex/version.h,
# dualhex-sim --version, the package config, the Python package's metadata read it).
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/VERSION" DUALHEX_VERSION LIMIT_COUNT 1)
if(NOT DUALHEX_VERSION MATCHES "^[0-9]+\\.[0-9]+\\.[0-9]+$")
  message(FATAL_ERROR "VERSION: '${DUALHEX_VERSION}' is not MAJOR.MINOR.PATCH (e.g. 0.1.0)")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS VERSION)
project(dualhex VERSION ${DUALHEX_VERSION} LANGUAGES C CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(DUALHEX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(DUALHEX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# -ffp-contract=off: no fused multiply-add, so results do not depend on which
# instructions the compiler picks (bitwise reproducibility across builds).
add_compile_options(-Wall -Wextra -ffp-contract=off)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# MuJoCo from the project environment .venv/ (scripts/setup.sh), or -DMUJOCO_ROOT=DIR.
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/scripts/cmake")
find_package(MuJoCo 4 REQUIRED)
# Every executable and the plugin library find libmujoco (and each other) by RPATH:
# nothing needs LD_LIBRARY_PATH. Installed, the executables find the plugin in the prefix's
# lib/ relative to themselves (the prefix can move) and everything finds the one libmujoco it
# was built against where FindMuJoCo found it (a wheel build sets an $ORIGIN-relative path).
set(CMAKE_BUILD_RPATH "${MuJoCo_LIBRARY_DIR}")
set(DUALHEX_INSTALL_MUJOCO_RPATH "" CACHE STRING
    "Where installed binaries look for libmujoco (empty: the folder FindMuJoCo found it in)")
set(_dualhex_mujoco_rpath "${DUALHEX_INSTALL_MUJOCO_RPATH}")
if(NOT _dualhex_mujoco_rpath)
  set(_dualhex_mujoco_rpath "${MuJoCo_LIBRARY_DIR}")
endif()
file(RELATIVE_PATH _dualhex_bin_to_lib "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
set(CMAKE_INSTALL_RPATH "\$ORIGIN/${_dualhex_bin_to_lib};${_dualhex_mujoco_rpath}")
find_package(tinyxml2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# Absolute path of the source tree, so tests (and, in the build tree, the executables:
# apps/runner/data_dirs.h) find models/ and scenarios/.
set(DUALHEX_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

# Installed models/ and scenarios/ (relative to the prefix; the executables look there,
# apps/runner/data_dirs.h; a wheel may put them elsewhere in its package).
set(DUALHEX_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/dualhex" CACHE STRING
    "Installed folder of models/ and scenarios/, relative to the prefix")

# <dualhex/version.h>: the version and the MuJoCo version built against (the controller's
# include path carries it; installed beside the controller's headers).
set(DUALHEX_GENERATED_INCLUDE_DIR "${CMAKE_CURRENT_BINARY_DIR}/generated/include")
configure_file(scripts/cmake/version.h.in "${DUALHEX_GENERATED_INCLUDE_DIR}/dualhex/version.h" @ONLY)

add_subdirectory(physics)
add_subdirectory(controller)
add_subdirectory(plugin)
add_subdirectory(apps)
# The Python package's extension dualhex._core (python/CMakeLists.txt: nanobind of
# DUALHEX_PYTHON; skipped with a warning when that interpreter lacks it). Not under the
# sanitizers: their run keeps to the C++ suite and the plugin's Python test.
option(DUALHEX_PYTHON_BINDINGS "Build the Python extension dualhex._core" ON)
if(DUALHEX_PYTHON_BINDINGS AND NOT DUALHEX_SANITIZE)
  add_subdirectory(python)
endif()
# Neither physics/ nor controller/ links MuJoCo (fails the configure step otherwise).
include(scripts/cmake/dualhex_layers.cmake)
# cmake --install: models, scenarios and the CMake package (the targets install themselves).
include(scripts/cmake/dualhex_install.cmake)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
