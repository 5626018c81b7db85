# Benchmarks: programs that print medians (never timed tests).
add_executable(locshade-bench-strokes
  stroke_bench.cpp
  bench_common.cpp
  bench_editor.cpp
  bench_eval.cpp
  bench_loop.cpp
  bench_meshes.cpp
  bench_plot.cpp
  bandwidth.cpp
  bust_cases.cpp)
target_include_directories(locshade-bench-strokes PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
locshade_add_shaders(locshade_bench_shaders rbf_eval_ssbo.comp bare_raster.vert bare_raster.frag)
target_link_libraries(locshade-bench-strokes PRIVATE locshade_engine locshade_bench_shaders
  locshade_oiio CLI11::CLI11 Threads::Threads)
target_compile_definitions(locshade-bench-strokes PRIVATE
  LOCSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The yardstick loop: sqrt without errno, so the compiler vectorises it.
set_source_files_properties(bench_loop.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)

# Frame throughput (frame replay, scaling, memory); runs locshade-replay as a child.
add_executable(locshade-bench-frames frame_bench.cpp bench_meshes.cpp bare_raster.cpp
  bench_plot.cpp bandwidth.cpp)
target_link_libraries(locshade-bench-frames PRIVATE locshade_engine locshade_bench_shaders
  locshade_oiio CLI11::CLI11 Threads::Threads)
add_dependencies(locshade-bench-frames locshade-replay)
target_compile_definitions(locshade-bench-frames PRIVATE LOCSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LOCSHADE_REPLAY_BINARY="$<TARGET_FILE:locshade-replay>")

# Refinement, global against local (edit/refine.h), CPU only; the bust it
# measures is read from ../shared/assets by path when present.
add_executable(locshade-bench-refine refine_bench.cpp bench_meshes.cpp)
target_include_directories(locshade-bench-refine PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(locshade-bench-refine PRIVATE locshade_engine CLI11::CLI11 Threads::Threads)
target_compile_definitions(locshade-bench-refine PRIVATE LOCSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The face-map bake at 1024^2 and 2048^2 (bake/face_map.h): medians of its own clocks.
add_executable(locshade-bench-face-map face_map_bench.cpp)
target_include_directories(locshade-bench-face-map PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(locshade-bench-face-map PRIVATE locshade_engine CLI11::CLI11)
target_compile_definitions(locshade-bench-face-map PRIVATE LOCSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The first stroke of a fresh process against a warm one (pipeline warm-up at
# session open); runs itself as a child per measurement.
add_executable(locshade-bench-first-stroke first_stroke_bench.cpp)
target_include_directories(locshade-bench-first-stroke PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(locshade-bench-first-stroke PRIVATE locshade_engine CLI11::CLI11)
target_compile_definitions(locshade-bench-first-stroke PRIVATE LOCSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
