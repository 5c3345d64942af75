# cmake --install BUILD --prefix DIR (issue 18; README.md "Install"). Included from the top
# CMakeLists.txt after the targets, which install themselves (controller/, plugin/, apps/):
#   bin/                          dualhex-sim, dualhex-render, dualhex-efficiency, dualhex-bench
#   lib/libdualhex_plugin.so      the engine plugins dualhex.vehicle, dualhex.rigid
#   lib/libdualhex_physics.a      the plant models (Eigen only)
#   lib/libdualhex_controller.a   the controller (Eigen and the physics)
#   include/dualhex/              physics/*.h, controller/*.h, plugin/*.h, version.h
#   share/dualhex/models/         scene.xml, dualhex.xml, the comparison vehicles
#   share/dualhex/scenarios/      the scenario and sweep files (they name ../models/)
#   lib/cmake/dualhex/            dualhexConfig.cmake: find_package(dualhex)
# Components: physics, controller, plugin, apps, data, cmake (cmake --install --component NAME).
include(CMakePackageConfigHelpers)

set(DUALHEX_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/dualhex")

# Whole folders, so a model that includes a new file installs it too. The scenario parser's
# fuzzer writes scenarios/fuzz_input.xml into the source tree (tests/fuzz/): not a scenario.
install(DIRECTORY models/ DESTINATION ${DUALHEX_INSTALL_DATADIR}/models COMPONENT data)
install(DIRECTORY scenarios/ DESTINATION ${DUALHEX_INSTALL_DATADIR}/scenarios COMPONENT data
        PATTERN fuzz_input.xml EXCLUDE)

install(EXPORT dualhex-physics-targets NAMESPACE dualhex:: DESTINATION ${DUALHEX_INSTALL_CMAKEDIR}
        FILE dualhex-physics-targets.cmake COMPONENT cmake)
install(EXPORT dualhex-controller-targets NAMESPACE dualhex:: DESTINATION ${DUALHEX_INSTALL_CMAKEDIR}
        FILE dualhex-controller-targets.cmake COMPONENT cmake)
install(EXPORT dualhex-plugin-targets NAMESPACE dualhex:: DESTINATION ${DUALHEX_INSTALL_CMAKEDIR}
        FILE dualhex-plugin-targets.cmake COMPONENT cmake)

# Paths the config hands to consumers, relative to the prefix (the installed tree can move).
set(DUALHEX_INSTALL_PLUGIN_LIBRARY
    "${CMAKE_INSTALL_LIBDIR}/${CMAKE_SHARED_LIBRARY_PREFIX}dualhex_plugin${CMAKE_SHARED_LIBRARY_SUFFIX}")
set(DUALHEX_INSTALL_MODELS_DIR "${DUALHEX_INSTALL_DATADIR}/models")
set(DUALHEX_INSTALL_SCENARIOS_DIR "${DUALHEX_INSTALL_DATADIR}/scenarios")
configure_package_config_file(scripts/cmake/dualhexConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/dualhexConfig.cmake"
  INSTALL_DESTINATION ${DUALHEX_INSTALL_CMAKEDIR}
  PATH_VARS DUALHEX_INSTALL_PLUGIN_LIBRARY DUALHEX_INSTALL_MODELS_DIR DUALHEX_INSTALL_SCENARIOS_DIR)
# 0.x: a minor release may change the interface, so a request for 0.1 accepts 0.1.z only.
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/dualhexConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/dualhexConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/dualhexConfigVersion.cmake"
        DESTINATION ${DUALHEX_INSTALL_CMAKEDIR} COMPONENT cmake)
