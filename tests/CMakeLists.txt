# One executable per tests/<module>[_topic]_test.cpp, linked to
# locshade_<module>; gtest_discover_tests registers every TEST with CTest.
include(GoogleTest)
add_library(locshade_testing STATIC testing/test_main.cpp testing/assets.cpp)
target_include_directories(locshade_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Suites that read frames and textures with OpenImageIO get it here (the
# golden comparisons, testing/golden.h, use the engine's io/png_read.h).
target_link_libraries(locshade_testing PUBLIC locshade_options locshade_oiio GTest::gtest)
target_compile_definitions(locshade_testing PUBLIC
  LOCSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${test_sources})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX MATCH "^[a-z]+" module ${name})
  add_executable(${name} ${src})
  # GPU-level suites compare against images on disk: they get the whole engine.
  # cli_*: the command line run as a user runs it (a real binary, which takes
  # no validation setting: one mode is enough).
  if(module STREQUAL "docs")
    # README.md and docs/*.md read as text: no engine.
    target_link_libraries(${name} PRIVATE locshade_testing)
  elseif(module STREQUAL "paint")
    # The painter's protocol and request guard (cli/paint), on the GPU.
    target_link_libraries(${name} PRIVATE locshade_paint locshade_testing)
  elseif(module MATCHES "^(render|replay|session|gpu|cli|bake)$")
    target_link_libraries(${name} PRIVATE locshade_engine locshade_testing)
    # CLI tests run the real binary.
    add_dependencies(${name} locshade-replay)
    target_compile_definitions(${name} PRIVATE LOCSHADE_REPLAY_BINARY="$<TARGET_FILE:locshade-replay>")
    if(module STREQUAL "cli")
      add_dependencies(${name} locshade-paint)
      target_compile_definitions(${name} PRIVATE LOCSHADE_PAINT_BINARY="$<TARGET_FILE:locshade-paint>")
    endif()
  else()
    target_link_libraries(${name} PRIVATE locshade_${module} locshade_testing)
  endif()
  # Every test runs under the validation layer's core checks (testing/gpu.h);
  # the GPU suites run once more whole under synchronization validation and
  # GPU-assisted validation, which catch races and out-of-bounds shader
  # accesses that lavapipe forgives.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "LOCSHADE_VALIDATION=core")
  if(module MATCHES "^(render|replay|session|gpu|paint|bake)$")
    foreach(mode sync gpuav)
      add_test(NAME ${name}.${mode} COMMAND ${name})
      set_tests_properties(${name}.${mode} PROPERTIES ENVIRONMENT "LOCSHADE_VALIDATION=${mode}")
    endforeach()
  endif()
endforeach()

# Test-only shaders (tests/shaders/): the deliberate hazard and out-of-bounds
# read gpu_validation_test expects the validation modes to report, and
# render_test's capture of the raster pass's vertex stage.
locshade_add_shaders(locshade_test_shaders shaders/test_copy.comp shaders/test_read_at.comp
  shaders/capture_toon.vert shaders/capture_toon.frag)
target_link_libraries(gpu_validation_test PRIVATE locshade_test_shaders)
target_link_libraries(render_test PRIVATE locshade_test_shaders)

# docs/ci.md's CI job on a bundled sample: goldens made by this build, the
# same log (passes), then a changed log (fails with its frames named, a diff
# image each, JUnit that validates): scripts/ci-example.sh.
add_test(NAME ci_example
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/ci-example.sh ${CMAKE_CURRENT_BINARY_DIR}/ci-example)
set_tests_properties(ci_example PROPERTIES TIMEOUT 300 ENVIRONMENT
  "LOCSHADE_REPLAY=$<TARGET_FILE:locshade-replay>;MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-cache")
