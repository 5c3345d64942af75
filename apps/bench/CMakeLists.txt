# dualhex-bench: Google Benchmark cases of issue 7 (bench/README.md). Not part of the test
# run; scripts/bench.sh runs it and writes bench/results.{json,md}. Included from
# apps/CMakeLists.txt after dualhex-render, whose OSMESA_LIB and STB_INCLUDE_DIR it reuses:
# the render cases link the renderer's sources directly.
find_package(benchmark REQUIRED)
add_executable(dualhex-bench
  dualhex_bench.cc
  ../render/gl_context.cc
  ../render/image_output.cc
  ../render/flight_renderer.cc
)
target_include_directories(dualhex-bench PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(dualhex-bench PRIVATE dualhex_runner benchmark::benchmark Threads::Threads ${OSMESA_LIB})
