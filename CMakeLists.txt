cmake_minimum_required(VERSION 3.25)
project(locshade VERSION 0.1.0 LANGUAGES C CXX)

# Every dependency comes from a Debian 12 package (scripts/install-deps.sh).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(LOCSHADE_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(LOCSHADE_TESTS "Build the GoogleTest suite" ON)
option(LOCSHADE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(LOCSHADE_BENCH "Build the benchmarks (bench/)" ON)

find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
find_package(glm REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
# Debian's OpenImageIOConfig.cmake lists /usr/include/opencv4 as an include
# directory, which exists only with libopencv-dev; use the library directly.
find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_library(OIIO_LIBRARY OpenImageIO REQUIRED)
find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)
add_library(locshade_oiio INTERFACE)
target_include_directories(locshade_oiio SYSTEM INTERFACE ${OIIO_INCLUDE_DIR})
target_link_libraries(locshade_oiio INTERFACE ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY})
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

include(cmake/warnings.cmake)
include(cmake/shaders.cmake)
include(cmake/modules.cmake)

add_subdirectory(shaders)
add_subdirectory(engine)
add_subdirectory(cli)
if(LOCSHADE_BENCH)
  add_subdirectory(bench)
endif()

if(LOCSHADE_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# --- fuzzing (scripts/fuzz.sh): libFuzzer targets in tests/fuzz, clang only ---
option(LOCSHADE_FUZZ "Build the libFuzzer targets (clang; ASan + UBSan)" OFF)
if(LOCSHADE_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
# --- end fuzzing ---
