# One static library per room of the engine; dependencies point one way:
# scene <- mesh <- edit; gpu (no glTF, no JSON); render uses gpu, edit, scene;
# io uses scene and edit; session (strokes applied live, undone exactly) uses
# render; bake (MToon textures) uses session and io; replay (the batch
# runner, report, export) uses them all; compare reads what replays wrote.
locshade_module(scene DEPS glm::glm TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json stb)
locshade_module(mesh DEPS locshade_scene)
locshade_module(edit DEPS locshade_mesh Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
# The dense kernels of the RBF solve (GEMM, TRSM in the greedy Cholesky) from
# Debian's OpenBLAS, which picks AVX2 / AVX-512 kernels for the CPU at run
# time (one binary for every x86-64 machine); Eigen alone is built for
# baseline SSE2. Only edit/ uses Eigen, so the define stays private to it.
find_library(LOCSHADE_OPENBLAS openblas REQUIRED)
target_compile_definitions(locshade_edit PRIVATE EIGEN_USE_BLAS LOCSHADE_OPENBLAS)
target_link_libraries(locshade_edit PUBLIC ${LOCSHADE_OPENBLAS})
# The fp64 RBF sums: sqrt without errno, so the compiler vectorises them.
set_source_files_properties(edit/rbf_sum.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
locshade_module(gpu DEPS Vulkan::Vulkan glm::glm locshade_shaders)
locshade_module(render DEPS locshade_gpu locshade_edit Threads::Threads)
# io writes PNG frames with libpng and EXR frames through OpenImageIO in a
# module loaded on the first one (exr/exr_module.cpp): linked, OpenImageIO
# brings 238 shared libraries (~90 MB resident) into every process.
find_package(PNG REQUIRED)
add_library(locshade_exr MODULE exr/exr_module.cpp)
target_link_libraries(locshade_exr PRIVATE locshade_options locshade_oiio)
target_include_directories(locshade_exr PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(locshade_exr PROPERTIES CXX_VISIBILITY_PRESET hidden)
locshade_module(io DEPS locshade_edit PNG::PNG ${CMAKE_DL_LIBS} nlohmann_json::nlohmann_json)
target_compile_definitions(locshade_io PRIVATE LOCSHADE_EXR_MODULE="$<TARGET_FILE:locshade_exr>")
add_dependencies(locshade_io locshade_exr)
# The editing session: keyframe store, resolver, brush table, undo (session/session.h).
locshade_module(session DEPS locshade_render)
# The MToon bake: offsets baked into shading-shift textures in UV space (bake/mtoon.h).
locshade_module(bake DEPS locshade_session locshade_io)
locshade_module(replay DEPS locshade_session locshade_io locshade_bake)
# Runs checked against goldens: a reader of replay output folders (compare/compare.h).
locshade_module(compare DEPS locshade_replay locshade_io nlohmann_json::nlohmann_json Threads::Threads)

# The engine's public face: everything the CLI and the tests link.
add_library(locshade_engine INTERFACE)
target_link_libraries(locshade_engine INTERFACE locshade_replay locshade_compare)
