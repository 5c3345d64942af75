# The controller library: pure C++17 on Eigen and the plant models of physics/ (its
# predictions reuse them: the slipstream, the rotor constants). It must never see MuJoCo: the
# target links Eigen and dualhex_physics only, its tests (tests/CMakeLists.txt) link nothing
# else, and scripts/cmake/dualhex_layers.cmake checks the link interface at configure time.
add_library(dualhex_controller STATIC
  src/geometry.cc
  src/pid.cc
  src/body_controller.cc
  src/allocation.cc
  src/frame_controller.cc
  src/mixer.cc
  src/reference.cc
  src/controller.cc
  src/estimator.cc
  src/disturbance_observer.cc
  src/interference_compensation.cc
  src/digital_filter.cc
)
target_include_directories(dualhex_controller PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${DUALHEX_GENERATED_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dualhex_controller PUBLIC dualhex_physics Eigen3::Eigen)
# Eigen's fixed-size types need no alignment tricks when not vectorised across
# structs we memcpy into mjData; keep them unaligned so a state struct is a plain bag of doubles.
target_compile_definitions(dualhex_controller PUBLIC EIGEN_MAX_STATIC_ALIGN_BYTES=0)
# Issue 8 (efficiency): general allocation, rigid-multirotor controller (the rotor power
# model is physics/'s).
target_sources(dualhex_controller PRIVATE src/general_allocation.cc src/rigid_controller.cc)
# The gain table by name (scenarios, sweeps, the plugin's config keys).
target_sources(dualhex_controller PRIVATE src/settings_fields.cc)

# Installed as a static archive (dualhex::controller, scripts/cmake/dualhex_install.cmake):
# a flight stack links it with nothing to ship at run time. Position-independent, so it also
# links into a consumer's shared library.
set_target_properties(dualhex_controller PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME controller)
install(TARGETS dualhex_controller EXPORT dualhex-controller-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT controller)
install(DIRECTORY include/dualhex/controller DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dualhex
        COMPONENT controller FILES_MATCHING PATTERN "*.h")
install(FILES ${DUALHEX_GENERATED_INCLUDE_DIR}/dualhex/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dualhex
        COMPONENT controller)
