# Benchmarks: programs that print medians (never timed tests).
add_executable(locshade-bench-strokes
  stroke_bench.cpp
  bench_common.cpp
  bench_meshes.cpp
  bench_pipeline.cpp
  bench_plot.cpp)
target_include_directories(locshade-bench-strokes PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(locshade-bench-strokes PRIVATE locshade_engine locshade_oiio CLI11::CLI11
  Threads::Threads)
target_compile_definitions(locshade-bench-strokes PRIVATE
  LOCSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
