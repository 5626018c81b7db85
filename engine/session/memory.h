#pragma once
// A memory budget that counts what is built, not only what is decoded. The
// loader's caps bound each accessor's values, but a few hundred bytes of
// glTF may declare a POSITION accessor of 44 million zero vertices (no
// bufferView), and what the session builds from it (the Scene's arrays, the
// welded topology, the BVHs of strokes, the GPU buffers, the frames) took
// 6 GB. So before anything is decoded, the bytes a session will hold are
// estimated from the counts the file declares (scene::DeclaredScene) and the
// frame size, and a scene past the budget is refused, naming the accessor of
// the primitive that costs most and the estimate.
//
// The estimate is an upper bound per stage, from the layouts of each
// stage's data (the constants in memory.cpp, each with the structure it
// counts). Measured here (/usr/bin/time -v): a 1M-vertex, 2M-triangle grid is
// estimated at 1.6 GiB (BVHs of kBvhFrames frames 1.0 of it) and peaked at
// 0.43 GB replayed without strokes, 0.70 GB with a stroke (one BVH); a 90k-vertex
// grid 0.36 GiB against 0.36 GB; LeePerrySmith 0.25 GiB against 0.12 GB. Not
// counted: what strokes add, which the log sizes (a key is 4 bytes per
// vertex and column of the instance it edits; a stroke's RBF solve grows
// with its constraint points).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "scene/load.h"
#include "scene/scene.h"

namespace locshade::session {

// The default --max-memory: a fixed 4 GiB rather than a share of this
// machine's RAM, so that a scene is accepted or refused alike on every
// machine (a farm's chunks on small and large workers, a laptop); 4 GiB holds
// about 2.5 million vertices with everything built from them (the bundled
// assets are estimated at 0.25 GiB at most) and fits the 8 GB machines
// artists paint on. Raise it with --max-memory for larger scenes.
inline constexpr std::uint64_t kDefaultMaxMemory = std::uint64_t{4} << 30;

// What frames cost: the size and format rendered.
struct FrameMemory {
  std::uint32_t width = 1280, height = 720;
  bool floatColor = false;  // half-float RGBA (EXR), else RGBA8
  bool sideBySide = false;  // before-after: two renders and a frame twice as wide
};

struct MemoryEstimate {
  std::uint64_t scene = 0;     // the loader's peak: the Scene's arrays and decoding transients
  std::uint64_t topology = 0;  // welded topology, one per primitive
  std::uint64_t bvh = 0;       // ray-cast BVHs: kBvhFrames frames of every instance
  std::uint64_t gpu = 0;       // every instance's buffers (lavapipe keeps them in host memory)
  std::uint64_t frames = 0;    // render targets, readback and frames queued for writing
  std::uint64_t fixed = 0;     // the process, the Vulkan driver and its compiled shaders
  std::uint64_t total() const { return scene + topology + bvh + gpu + frames + fixed; }
  // "6.1 GiB (scene 2.0, topology 1.1, BVHs 1.9, GPU buffers 0.9, frames 0.04, driver 0.25)"
  std::string describe() const;
};

MemoryEstimate estimateMemory(const scene::DeclaredScene& declared, const FrameMemory& frames);

// Throws locshade::Error when the estimate is over `budget` bytes:
// "<file>: <the costliest primitive's POSITION accessor>: <V> vertices and
// <T> triangles (<N> instance(s)): the scene would need about <estimate>,
// over --max-memory <budget> (...)".
void checkMemory(const scene::DeclaredScene& declared, const FrameMemory& frames,
                 std::uint64_t budget, const std::string& file);

// scene::load with checkMemory before anything is decoded; `estimate`, when
// given, receives the estimate.
scene::Scene loadScene(const std::filesystem::path& file, std::uint64_t budget,
                       const FrameMemory& frames, MemoryEstimate* estimate = nullptr);

// What `budget` leaves for strokes (SessionSettings::strokeMemory) beside
// the scene's `estimate`.
inline std::uint64_t strokeMemory(std::uint64_t budget, const MemoryEstimate& estimate) {
  return budget > estimate.total() ? budget - estimate.total() : 0;
}

// "4 GiB", "512 MiB", "1.5 GiB" for messages.
std::string describeBytes(std::uint64_t bytes);

}  // namespace locshade::session
