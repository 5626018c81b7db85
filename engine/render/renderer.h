#pragma once
// Per-frame orchestration: pose -> deform pass -> shading-term pass -> toon
// raster -> readback, recorded into one command buffer per frame with GPU
// timestamps between the passes.
#include <cstdint>
#include <map>
#include <memory>
#include <tuple>
#include <vector>

#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/pipeline.h"
#include "gpu/target.h"
#include "render/gpu_scene.h"
#include "render/view.h"
#include "scene/pose.h"

namespace locshade::render {

struct RenderSettings {
  std::uint32_t width = 1280;
  std::uint32_t height = 720;
  bool floatColor = false;  // RGBA16F linear (EXR) instead of RGBA8 sRGB (PNG)
  // Where no surface is drawn: sRGB colour and alpha (straight, not
  // premultiplied). Transparent black by default; the replay's default is
  // opaque (replay::ReplayOptions::background).
  glm::vec4 background{0.0f};
};

// The toon shader's parameters (the stroke log's `shading` object).
struct ShadingParams {
  float threshold = 0.5f;          // d0 of eq. 1
  float specularThreshold = 0.9f;  // applies to H.N + o
  float shininess = 32.0f;         // Blinn exponent (continuous tone only)
  bool continuous = false;         // section 3.5's continuous tone
  // Shade colour = base colour x shadeLevel; lit colour = base colour (under a
  // white light of intensity 1). 0.4 keeps shade readable but distinct.
  float shadeLevel = 0.4f;
  glm::vec3 specularColor{0.6f};  // highlight colour added inside the highlight band
};

// Classes: lit / shade / highlight of lights 0-2 in R, G, B (layout.h, kViewClasses).
enum class ViewMode : std::uint32_t {
  Toon = 0,
  Offset = 1,
  Contours = 2,
  Unedited = 3,
  Classes = 4
};

// Offsets to add to an instance's terms this frame: a buffer of
// `columns` floats per vertex; per light, the column of its diffuse and
// specular offset, or -1 when that channel is unedited.
// An instance's offsets for the frame, as the raster pass fetches them (vertex
// attributes): [vertex][kOffsetSlots] floats, slot 2 * light + channel
// (0 diffuse, 1 specular), 0 where unedited. The buffer needs vertex-buffer
// usage; replay::Editor::offsetsAt's blend writes it.
struct OffsetBinding {
  const gpu::Buffer* buffer = nullptr;
};

struct FrameState {
  const scene::Pose* pose = nullptr;
  CameraState camera;
  std::vector<LightState> lights;  // 1 .. kMaxLights
  ShadingParams shading;
  ViewMode view = ViewMode::Toon;
  scene::Bounds bounds;                // frame-0 bounds (near/far planes)
  std::vector<OffsetBinding> offsets;  // per instance, or empty: no edits
};

// GPU time per pass of the last frame, milliseconds (timestamps), and counts.
struct FrameTimings {
  double deformMs = 0.0;
  double termsMs = 0.0;
  double rasterMs = 0.0;
  double readbackMs = 0.0;
  double submitWaitMs = 0.0;  // CPU wall time of record + submit + wait
  std::uint32_t deformDispatches = 0;
  std::uint32_t termDispatches = 0;
  std::uint32_t passesSkipped = 0;  // deform/terms dispatches whose inputs had not changed
  std::uint64_t uploadedBytes = 0;  // per-frame uploads (joint matrices, weights, frame data)
};

// One frame read back: RGBA8 sRGB, or RGBA16F linear when floatColor.
struct FrameImage {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  bool isFloat = false;
  std::vector<std::uint8_t> pixels;  // width * height * (4 or 8) bytes, top row first
};

class Renderer {
 public:
  Renderer(gpu::Context& context, const scene::Scene& scene, const RenderSettings& settings);
  ~Renderer();

  // Runs the compute passes (deform, terms) for `frame` and waits; the posed
  // geometry and terms stay resident in gpuScene() (used by the editing code).
  void computePasses(const FrameState& frame, FrameTimings* timings = nullptr);
  // Compute passes, raster and readback of one frame.
  FrameImage render(const FrameState& frame, FrameTimings* timings = nullptr);

  // Bumped whenever a compute pass rewrites the posed positions, normals or
  // shading terms in gpuScene() (a pass whose inputs did not change is
  // skipped and bumps nothing). Code that reads those buffers between frames
  // (the stroke editor) keeps the generation it posed at and re-poses when it
  // differs, so rendering another frame never changes what a stroke computes.
  std::uint64_t poseGeneration() const { return poseGeneration_; }

  GpuScene& gpuScene() { return gpuScene_; }
  const scene::Scene& scene() const { return scene_; }
  const RenderSettings& settings() const { return settings_; }
  gpu::Context& context() { return context_; }
  double aspect() const { return double(settings_.width) / double(settings_.height); }

 private:
  struct Raster;
  // Uploads the frame's inputs, records the passes, submits and waits.
  FrameTimings runFrame(const FrameState& frame, bool raster);
  void writeFrameData(const FrameState& frame);
  void writePerFrameInputs(const FrameState& frame, std::uint64_t& uploaded);
  void recordCompute(VkCommandBuffer cb, const FrameState& frame, FrameTimings& t);
  void recordRaster(VkCommandBuffer cb, const FrameState& frame);
  const Raster& rasterFor(const FrameState& frame, std::uint32_t lights);
  void readTimestamps(FrameTimings& t, bool raster);
  VkClearColorValue clearColor() const;

  gpu::Context& context_;
  const scene::Scene& scene_;
  RenderSettings settings_;
  GpuScene gpuScene_;
  gpu::Buffer frameData_;
  std::vector<std::uint8_t> lastFrameData_;  // what frameData_ holds
  bool frameDataChanged_ = true;
  gpu::ComputePipeline deform_;
  gpu::ComputePipeline terms_;
  // Toon pipelines per (view mode, tone, light count), created on first use.
  std::map<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>, std::unique_ptr<Raster>>
      rasters_;
  gpu::RenderTarget target_;
  std::uint64_t poseGeneration_ = 0;
  VkQueryPool queries_ = VK_NULL_HANDLE;
  double timestampPeriodNs_ = 0.0;
};

// Converts scene-side light/camera state into the shader's FrameData block.
std::uint32_t lightTypeCode(LightState::Type type);

}  // namespace locshade::render
