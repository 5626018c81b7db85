# Warnings and common settings live on one interface target that every
# project target links, so nothing leaks into imported dependencies.
add_library(locshade_options INTERFACE)
target_compile_options(locshade_options INTERFACE
  -Wall -Wextra -Wshadow -Wconversion -Wsign-conversion -Wpedantic
  -Wno-missing-field-initializers)
if(LOCSHADE_WERROR)
  target_compile_options(locshade_options INTERFACE -Werror)
endif()
if(LOCSHADE_SANITIZE)
  # float-cast-overflow (a float out of an integer's range: UB) is not in GCC's
  # "undefined" group; signed-integer-overflow is, and is named so that it
  # stays on whatever the group holds; nothing recovers (UBSan's default
  # prints and goes on), so any finding fails its test.
  # _GLIBCXX_ASSERTIONS bounds-checks std containers (ABI-neutral), which ASan
  # cannot do inside a vector's capacity.
  target_compile_options(locshade_options INTERFACE
    -fsanitize=address,undefined,float-cast-overflow,signed-integer-overflow
    -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  target_compile_definitions(locshade_options INTERFACE _GLIBCXX_ASSERTIONS)
  target_link_options(locshade_options INTERFACE
    -fsanitize=address,undefined,float-cast-overflow,signed-integer-overflow)
endif()
# GLM: radians everywhere, Vulkan's [0, 1] clip depth.
target_compile_definitions(locshade_options INTERFACE
  GLM_FORCE_RADIANS GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_ENABLE_EXPERIMENTAL)
