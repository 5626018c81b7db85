#pragma once
// Per-frame orchestration. A frame (render) is one raster submit whose vertex
// stage poses, shades and offsets every vertex (toon_vertex.glsl: rigid
// instances through their matrix, skins of up to kUniformJoints joints
// skinned there, the L.N / H.N terms, and the keyframe blend when it is given
// both keyframes), preceded by a compute submit only for what the vertex
// stage cannot do (deform.comp: morph targets, larger skins). The editor's
// computePasses runs deform and terms as compute passes so their results stay
// readable in gpuScene().
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/pipeline.h"
#include "gpu/target.h"
#include "render/gpu_scene.h"
#include "render/toon_pipeline.h"
#include "render/view.h"
#include "scene/pose.h"
#include "shaders/layout.h"

namespace locshade::render {

struct RenderSettings {
  std::uint32_t width = 1280;
  std::uint32_t height = 720;
  bool floatColor = false;  // RGBA16F linear (EXR) instead of RGBA8 sRGB (PNG)
  // Where no surface is drawn: sRGB colour and alpha (straight, not
  // premultiplied). Transparent black by default; the replay's default is
  // opaque (replay::ReplayOptions::background).
  glm::vec4 background{0.0f};
  // Skins of up to kUniformJoints joints (without morph targets) are skinned in
  // the raster pass's vertex stage. false: through deform.comp first (for
  // benchmarks and tests that compare the two paths).
  bool skinInVertexStage = true;
  // Primitives of one base colour in the toon tone read each pixel's colour
  // from a palette made once per frame (render/palette.h). false: toon.frag
  // shades every pixel (tests compare the two).
  bool flatColorPalette = true;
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

// An instance's offsets for the frame, fetched by the raster pass as vertex
// attributes from `a` (and `b`): [vertex][columns] floats, slot 2 * light +
// channel (0 diffuse, 1 specular) in column slotColumn[slot], -1 where that
// channel is unedited. With `b`, the vertex stage blends the two keyframes,
// mix(a, b, weight) (section 3.2), so no blend pass runs; without, `a` is the
// frame's offsets as they are. The default layout is what blend.comp's frame
// mode writes ([vertex][kOffsetSlots], slot s in column s). Buffers need
// vertex-buffer usage.
struct OffsetBinding {
  const gpu::Buffer* buffer = nullptr;                // a
  const gpu::Buffer* next = nullptr;                  // b, or null
  float weight = 0.0f;                                // t of mix(a, b, t)
  std::uint32_t columns = gpu::layout::kOffsetSlots;  // >= 1; slots read columns 0..7
  std::array<std::int32_t, gpu::layout::kOffsetSlots> slotColumn{0, 1, 2, 3, 4, 5, 6, 7};
  // The offset of slot s (2·light + channel) at glTF vertex v, read from the
  // host-mapped buffers, in double: a + t·(b − a) (0 for an unedited slot).
  double slotValue(std::uint32_t vertex, std::uint32_t slot) const;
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

// Where the time of one renderer call went, in milliseconds, and counts.
// Every time is a CPU wall clock (std::chrono::steady_clock) around one step:
// lavapipe runs a submit on its queue thread and the fence wait returns when
// all of it has finished, so the wall around a submit is what its work cost.
// (GPU timestamps are not used: lavapipe writes them when its rasterizer
// thread reaches them, after compute work that ran earlier on the queue
// thread.) Each kind of pass has its own submit (~0.1 ms each) for that.
struct FrameTimings {
  double deformMs = 0.0;      // the deform.comp submit (record + submit + wait); 0: none ran
  double termsMs = 0.0;       // the terms.comp submit (computePasses only)
  double rasterMs = 0.0;      // the raster submit: vertex stage, rasterisation, copy to the
                              // host-visible buffer (render only)
  double readbackMs = 0.0;    // copying the pixels out of the mapped buffer (render only)
  double submitWaitMs = 0.0;  // the whole call: uploads, the submits above, finite checks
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
  // One frame: deform.comp for the instances that need it, then the raster
  // pass and the readback. Leaves the terms in gpuScene() as they were, and
  // the posed geometry of every instance the vertex stage poses itself.
  FrameImage render(const FrameState& frame, FrameTimings* timings = nullptr);

  // Bumped whenever a compute pass rewrites the posed positions, normals or
  // shading terms in gpuScene() (a pass whose inputs did not change is
  // skipped and bumps nothing). Code that reads those buffers between frames
  // (the stroke editor) keeps the generation it posed at and re-poses when it
  // differs, so rendering another frame never changes what a stroke computes.
  std::uint64_t poseGeneration() const { return poseGeneration_; }

  // What the raster pass binds for `instance` in `frame` (toon_pipeline.h);
  // the vertex stage reads it with frameData() after the frame's uploads
  // (render, computePasses). Tests capture the vertex stage with it.
  ToonDraw toonDraw(const FrameState& frame, std::size_t instance) const;
  const gpu::Buffer& frameData() const { return frameData_; }

  GpuScene& gpuScene() { return gpuScene_; }
  const GpuScene& gpuScene() const { return gpuScene_; }
  const scene::Scene& scene() const { return scene_; }
  const RenderSettings& settings() const { return settings_; }
  gpu::Context& context() { return context_; }
  double aspect() const { return double(settings_.width) / double(settings_.height); }

 private:
  struct Raster;
  void writeFrameData(const FrameState& frame);
  void writePerFrameInputs(const FrameState& frame, std::uint64_t& uploaded);
  // Whether instance b's pixels read its palette in `frame`.
  bool usesPalette(const InstanceBuffers& b, const FrameState& frame) const;
  void writePalettes(const FrameState& frame, std::uint64_t& uploaded);
  // Whether the raster pass skins instance i itself (no deform.comp for it).
  bool vertexStageSkins(const InstanceBuffers& b) const;
  // Deform (deformAll: every deforming instance, else only those the vertex
  // stage cannot pose) and, with terms, the terms pass; one submit each.
  void runCompute(const FrameState& frame, bool deformAll, bool terms, FrameTimings& t);
  // The deform pass of the instances whose inputs or matrix changed.
  void runDeform(const FrameState& frame, bool deformAll, FrameTimings& t);
  // The shading-terms pass of the instances whose geometry, lights or eye changed.
  void runTerms(const FrameState& frame, FrameTimings& t);
  void recordRaster(VkCommandBuffer cb, const FrameState& frame);
  const Raster& rasterFor(const ToonVariant& variant);
  VkClearColorValue clearColor() const;

  gpu::Context& context_;
  const scene::Scene& scene_;
  RenderSettings settings_;
  GpuScene gpuScene_;
  gpu::Buffer frameData_;
  std::vector<std::uint8_t> lastFrameData_;  // what frameData_ holds
  std::uint64_t frameDataVersion_ = 0;       // bumped when frameData_ is rewritten
  const gpu::ComputePipeline& deform_;       // shared per context (Context::computePipeline)
  const gpu::ComputePipeline& terms_;
  gpu::PipelineLayout rasterLayout_;  // every toon variant's: frame block, joint block, ToonPush
  // Toon pipelines per specialization (view, tone, lights, vertex source,
  // offset layout, encoding), created on first use.
  std::map<std::vector<std::uint32_t>, std::unique_ptr<Raster>> rasters_;
  gpu::RenderTarget target_;
  std::uint64_t poseGeneration_ = 0;
};

// Converts scene-side light/camera state into the shader's FrameData block.
std::uint32_t lightTypeCode(LightState::Type type);

}  // namespace locshade::render
