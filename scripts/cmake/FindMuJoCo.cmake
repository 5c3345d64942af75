# FindMuJoCo: the imported target mujoco::mujoco from MuJoCo's PyPI wheel (mujoco-core),
# a release archive or a source install.
#
# The wheel ships libmujoco.so.X.Y.Z (versioned name only) and include/mujoco/ in its
# package folder, but no CMake config, so the target is made here from those two paths.
#
# Inputs (cache variables):
#   MUJOCO_ROOT     a folder with include/mujoco/mujoco.h and lib/libmujoco.so* (release
#                   archive, `cmake --install` of a source tree); wins over the wheel
#   DUALHEX_PYTHON  the interpreter whose `import mujoco` names the wheel's folder
#                   (default: .venv/bin/python of the source tree, made by scripts/setup.sh)
# Outputs: mujoco::mujoco, MuJoCo_VERSION, MuJoCo_LIBRARY, MuJoCo_LIBRARY_DIR, MuJoCo_INCLUDE_DIR.
#
# Link the plugin to this very file and never to a static or second copy: MuJoCo's plugin
# table lives inside libmujoco, and a plugin registered in another copy is "unknown" to
# the one that parses the model.
set(MUJOCO_ROOT "" CACHE PATH "MuJoCo release archive or install folder (default: the wheel in .venv/)")
set(DUALHEX_PYTHON "${CMAKE_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH "Python with the mujoco package")

set(_mj_hint "")
if(MUJOCO_ROOT)
  set(_mj_include_hints "${MUJOCO_ROOT}/include")
  set(_mj_lib_hints "${MUJOCO_ROOT}/lib" "${MUJOCO_ROOT}/lib64" "${MUJOCO_ROOT}")
  set(_mj_hint "MUJOCO_ROOT=${MUJOCO_ROOT}")
else()
  if(NOT EXISTS "${DUALHEX_PYTHON}")
    message(FATAL_ERROR "FindMuJoCo: ${DUALHEX_PYTHON} does not exist. Run scripts/setup.sh (it makes .venv/ "
                        "with MuJoCo from PyPI), or pass -DMUJOCO_ROOT=DIR for a MuJoCo release archive.")
  endif()
  execute_process(
    COMMAND "${DUALHEX_PYTHON}" -c "import mujoco, os; print(os.path.dirname(mujoco.__file__))"
    OUTPUT_VARIABLE _mj_pkg OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _mj_rc ERROR_VARIABLE _mj_err)
  if(NOT _mj_rc EQUAL 0)
    message(FATAL_ERROR "FindMuJoCo: `${DUALHEX_PYTHON} -c 'import mujoco'` failed:\n${_mj_err}\n"
                        "Run scripts/setup.sh, or pass -DMUJOCO_ROOT=DIR.")
  endif()
  set(_mj_include_hints "${_mj_pkg}/include")
  set(_mj_lib_hints "${_mj_pkg}")
  set(_mj_hint "the mujoco package of ${DUALHEX_PYTHON} (${_mj_pkg})")
endif()

find_path(MuJoCo_INCLUDE_DIR mujoco/mujoco.h HINTS ${_mj_include_hints} NO_DEFAULT_PATH)
file(GLOB _mj_libs LIST_DIRECTORIES false)
foreach(_dir ${_mj_lib_hints})
  file(GLOB _found "${_dir}/libmujoco.so.*.*.*")
  list(APPEND _mj_libs ${_found})
endforeach()
list(SORT _mj_libs)
list(LENGTH _mj_libs _mj_count)
if(NOT MuJoCo_INCLUDE_DIR OR _mj_count EQUAL 0)
  message(FATAL_ERROR "FindMuJoCo: no include/mujoco/mujoco.h and libmujoco.so.X.Y.Z in ${_mj_hint}")
endif()
list(GET _mj_libs -1 MuJoCo_LIBRARY)
get_filename_component(MuJoCo_LIBRARY_DIR "${MuJoCo_LIBRARY}" DIRECTORY)
string(REGEX MATCH "libmujoco\\.so\\.([0-9]+\\.[0-9]+\\.[0-9]+)$" _ "${MuJoCo_LIBRARY}")
set(MuJoCo_VERSION "${CMAKE_MATCH_1}")

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(MuJoCo REQUIRED_VARS MuJoCo_LIBRARY MuJoCo_INCLUDE_DIR VERSION_VAR MuJoCo_VERSION)

if(MuJoCo_FOUND AND NOT TARGET mujoco::mujoco)
  add_library(mujoco::mujoco SHARED IMPORTED)
  set_target_properties(mujoco::mujoco PROPERTIES
    IMPORTED_LOCATION "${MuJoCo_LIBRARY}"
    IMPORTED_SONAME "libmujoco.so.${MuJoCo_VERSION}"
    INTERFACE_INCLUDE_DIRECTORIES "${MuJoCo_INCLUDE_DIR}")
endif()
