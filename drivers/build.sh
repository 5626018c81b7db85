#!/usr/bin/env bash
# Builds drivers/refine_driver against ./build's engine libraries (after
# scripts/build.sh). Not part of the CMake build: a measuring tool only.
set -euo pipefail
cd "$(dirname "$0")/.."
ninja -C build locshade_edit locshade_mesh locshade_scene >/dev/null
c++ -O2 -g -DNDEBUG -std=c++20 -DGLM_ENABLE_EXPERIMENTAL -DGLM_FORCE_DEPTH_ZERO_TO_ONE \
  -DGLM_FORCE_RADIANS -DLOCSHADE_SOURCE_DIR=\"$PWD\" -Iengine -Ibench -isystem /usr/include/eigen3 \
  drivers/refine_driver.cpp bench/bench_meshes.cpp -o build/refine_driver \
  build/engine/liblocshade_edit.a build/engine/liblocshade_mesh.a build/engine/liblocshade_scene.a \
  /usr/lib/x86_64-linux-gnu/libtinygltf.so.2.7.0 -lstb -lpthread -lopenblas
