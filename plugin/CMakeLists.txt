# libdualhex_plugin: the engine plugins dualhex.vehicle and dualhex.rigid (registered when the
# library is loaded), the rotor, reaction-torque and sensor models, the configuration read
# from the MJCF, and the controller run inside mj_step. It links the very libmujoco that
# FindMuJoCo found (never a static or second copy: MuJoCo's plugin table lives in it).
add_library(dualhex_plugin SHARED
  src/body_wrenches.cc
  src/instance_names.cc
  src/engine_plugin.cc
  src/plugin_config.cc
  src/plugin_sensors.cc
  src/rotor_model.cc
  src/rotor_set.cc
  src/thrust_arrows.cc
  src/vehicle_model.cc
  src/imperfections.cc
  src/ideal_measurement.cc
  src/sensors.cc
  src/imu_vibration.cc
  src/sensor_fields.cc
  src/vehicle_plugin.cc
  src/vehicle_aero.cc
  src/plugin_state_offsets.cc
  src/rigid_multirotor.cc
)
target_include_directories(dualhex_plugin PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Installed, the package config makes dualhex::mujoco of the very libmujoco found here.
target_link_libraries(dualhex_plugin PUBLIC dualhex_controller
  $<BUILD_INTERFACE:mujoco::mujoco> $<INSTALL_INTERFACE:dualhex::mujoco>)

# Installed as dualhex::plugin (scripts/cmake/dualhex_install.cmake): loaded by path
# (mj_loadPluginLibrary; dualhex_PLUGIN_LIBRARY) or linked. No SONAME version: MuJoCo and
# the Python package load it by its file name.
set_target_properties(dualhex_plugin PROPERTIES EXPORT_NAME plugin)
install(TARGETS dualhex_plugin EXPORT dualhex-plugin-targets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT plugin)
install(DIRECTORY include/dualhex/plugin DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dualhex
        COMPONENT plugin FILES_MATCHING PATTERN "*.h")
