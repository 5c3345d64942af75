# Issue 8: the efficiency comparison. dualhex_efficiency (library): the rigid comparison
# vehicles flown through scenario files, power and energy of one flight; dualhex-efficiency:
# every task on every vehicle, table and JSON (docs/efficiency.md).
add_library(dualhex_efficiency STATIC rigid_simulation.cc efficiency_run.cc)
target_include_directories(dualhex_efficiency PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dualhex_efficiency PUBLIC dualhex_runner)

add_executable(dualhex-efficiency dualhex_efficiency.cc)
target_link_libraries(dualhex-efficiency PRIVATE dualhex_efficiency CLI11::CLI11 Threads::Threads)
