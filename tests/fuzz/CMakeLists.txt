# libFuzzer targets (-DLOCSHADE_FUZZ=ON with clang; run them with scripts/fuzz.sh):
#   fuzz_stroke_log  edit::parseStrokeLog
#   fuzz_gltf        scene::loadFromMemory (the whole of scene::load: tinygltf, GLB,
#                    external files through the gate, image headers and decoding)
# Every project target in this build is compiled with coverage, ASan and UBSan.
# Debian's libtinygltf.so and libstb.so are not instrumented, so tinygltf and
# stb_image are compiled here from their headers and replace them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LOCSHADE_FUZZ needs clang: configure with CC=clang-14 CXX=clang++-14")
endif()

set(fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
target_compile_options(locshade_options INTERFACE ${fuzz_sanitizers} -fsanitize=fuzzer-no-link)
target_compile_definitions(locshade_options INTERFACE _GLIBCXX_ASSERTIONS)
target_link_options(locshade_options INTERFACE -fsanitize=address,undefined)

find_path(STB_IMAGE_DIR stb_image.h PATHS /usr/include/stb REQUIRED)
add_library(locshade_fuzz_thirdparty STATIC third_party.cpp)
target_include_directories(locshade_fuzz_thirdparty SYSTEM PUBLIC ${STB_IMAGE_DIR})
target_link_libraries(locshade_fuzz_thirdparty PUBLIC nlohmann_json::nlohmann_json)
target_compile_options(locshade_fuzz_thirdparty PRIVATE ${fuzz_sanitizers}
                       -fsanitize=fuzzer-no-link -w)
target_compile_definitions(locshade_fuzz_thirdparty PRIVATE _GLIBCXX_ASSERTIONS)

# locshade_scene links TinyGLTF::TinyGLTF and stb (engine/CMakeLists.txt): swap in
# the instrumented build for every target of this build tree.
foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
  get_target_property(libs locshade_scene ${property})
  list(TRANSFORM libs REPLACE "^(TinyGLTF::TinyGLTF|stb)$" locshade_fuzz_thirdparty)
  list(REMOVE_DUPLICATES libs)
  set_property(TARGET locshade_scene PROPERTY ${property} "${libs}")
endforeach()

set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
foreach(target stroke_log gltf)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  # The saved corpus and every past crash must run clean (scripts/fuzz.sh
  # does this too, then fuzzes).
  add_test(NAME fuzz_${target}.replay
           COMMAND fuzz_${target} -runs=0 ${fuzz_dir}/corpus/${target} ${fuzz_dir}/crashes/${target})
endforeach()
# The parser's own source rather than all of locshade_edit, whose Eigen code
# takes minutes to compile under the sanitizers.
target_sources(fuzz_stroke_log PRIVATE ${PROJECT_SOURCE_DIR}/engine/edit/stroke_log.cpp
                                       ${PROJECT_SOURCE_DIR}/engine/edit/spelling.cpp
                                       ${PROJECT_SOURCE_DIR}/engine/edit/brush_fields.cpp)
target_include_directories(fuzz_stroke_log PRIVATE ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(fuzz_stroke_log PRIVATE locshade_options glm::glm
                      nlohmann_json::nlohmann_json)
target_link_libraries(fuzz_gltf PRIVATE locshade_scene)
