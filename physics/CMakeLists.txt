# The plant models: pure C++17 on Eigen, shared by the engine plugin (the simulated vehicle)
# and the controller (its predictions). It must never see MuJoCo, nor the controller: the
# target links Eigen only, its tests (tests/CMakeLists.txt) link nothing else, and
# scripts/cmake/dualhex_layers.cmake checks both at configure time.
add_library(dualhex_physics STATIC
  src/random.cc
  src/propulsion.cc
  src/propulsion_data.cc
  src/power_model.cc
  src/wind.cc
  src/aerodynamics.cc
)
target_include_directories(dualhex_physics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dualhex_physics PUBLIC Eigen3::Eigen)
# As the controller's (controller/CMakeLists.txt): unaligned fixed-size Eigen types, so the
# state structs stay plain bags of doubles; every user sees the same layout.
target_compile_definitions(dualhex_physics PUBLIC EIGEN_MAX_STATIC_ALIGN_BYTES=0)

# Installed as a static archive (dualhex::physics, scripts/cmake/dualhex_install.cmake),
# position-independent like the controller, which links it.
set_target_properties(dualhex_physics PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME physics)
install(TARGETS dualhex_physics EXPORT dualhex-physics-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT physics)
install(DIRECTORY include/dualhex/physics DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dualhex
        COMPONENT physics FILES_MATCHING PATTERN "*.h")
