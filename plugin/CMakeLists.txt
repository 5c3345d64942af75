# The MuJoCo side: rotor and reaction-torque models, configuration read from the MJCF,
# the controller run inside mj_step. MuJoCo 2.2.2 specifics live in src/mujoco222_callbacks.cc.
add_library(dualhex_plugin SHARED
  src/rotor_model.cc
  src/vehicle_model.cc
  src/imperfections.cc
  src/ideal_measurement.cc
  src/sensors.cc
  src/vehicle_plugin.cc
  src/mujoco222_callbacks.cc
  src/mujoco_errors.cc
)
target_include_directories(dualhex_plugin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dualhex_plugin PUBLIC dualhex_controller mujoco::mujoco PRIVATE Threads::Threads)
# Issue 8 (efficiency): the rigid multirotor (fixed-tilt / coplanar hexarotor) in MuJoCo.
target_sources(dualhex_plugin PRIVATE src/rigid_multirotor.cc)
