// tinygltf and stb_image compiled with the fuzz build's instrumentation, in
// place of Debian's uninstrumented libtinygltf.so and libstb.so (see
// CMakeLists.txt). Only for LOCSHADE_FUZZ builds.
#define TINYGLTF_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <tiny_gltf.h>
