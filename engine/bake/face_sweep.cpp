#include "bake/face_sweep.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "edit/light_keys.h"
#include "error.h"
#include "gpu/buffer.h"
#include "gpu/pipeline.h"
#include "shaders/bake_dilate_comp.h"
#include "shaders/face_sweep_comp.h"
#include "shaders/layout.h"

namespace locshade::bake {
namespace {

namespace layout = gpu::layout;
constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;
constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

// ---- the sweep's table ----

struct ProbeElevations {
  double above, below;
};
ProbeElevations probeElevations(const HeadFrame& head) {
  const double limit = 89.0 * kDegree;
  return {std::clamp(head.elevation + kElevationProbeDegrees * kDegree, -limit, limit),
          std::clamp(head.elevation - kElevationProbeDegrees * kDegree, -limit, limit)};
}

// Rows of the six sets (layout.h, FaceSweepPush), `channels` floats each
// padded to a multiple of 4.
std::vector<float> rowsOf(const HeadFrame& head, std::span<const glm::dvec3> keyDirections,
                          std::uint32_t channels) {
  const std::uint32_t stride = 4 * ((channels + 3) / 4);
  std::vector<float> rows;
  const auto add = [&](std::uint32_t count, int side, double elevation) {
    for (std::uint32_t s = 0; s < count; ++s) {
      const double angle = kPi * double(s) / double(count - 1);
      const glm::dvec3 towards = towardsLight(head, angle, side, elevation);
      // light keys blend by the direction the light travels
      const std::vector<double> w = edit::lightKeyWeights(keyDirections, -towards);
      std::vector<float> row(stride, 0.0f);
      row[0] = static_cast<float>(towards.x);
      row[1] = static_cast<float>(towards.y);
      row[2] = static_cast<float>(towards.z);
      row[3] = 1.0f;
      for (std::size_t k = 0; k < w.size(); ++k) row[4 + k] = static_cast<float>(w[k]);
      rows.insert(rows.end(), row.begin(), row.end());
    }
  };
  const ProbeElevations e = probeElevations(head);
  add(kFaceSweepAngles, +1, head.elevation);
  add(kFaceSweepAngles, -1, head.elevation);
  add(kFaceProbeAngles, +1, e.above);
  add(kFaceProbeAngles, +1, e.below);
  add(kFaceProbeAngles, -1, e.above);
  add(kFaceProbeAngles, -1, e.below);
  return rows;
}

gpu::Buffer floatBuffer(gpu::Context& context, std::span<const float> values, const char* name) {
  gpu::Buffer b(context, std::max<VkDeviceSize>(values.size_bytes(), 16), kStorage, name);
  if (!values.empty()) b.write(values);
  return b;
}

}  // namespace

std::vector<float> faceSweepRows(const HeadFrame& head, std::span<const glm::dvec3> keyDirections,
                                 std::uint32_t channels) {
  return rowsOf(head, keyDirections, channels);
}

FaceSweep sweepFace(gpu::Context& context, const FaceSweepInput& input) {
  const std::uint32_t size = input.size;
  const std::size_t texels = std::size_t{size} * size;
  const std::size_t count = input.channels;
  if (input.planar.size() != count * texels || input.spread.size() != count * texels ||
      input.tolerance.size() != count ||
      input.rows.size() != 4 * ((count + 3) / 4) * (2 * kFaceSweepAngles + 4 * kFaceProbeAngles) ||
      count < 4 || count > layout::kFaceMaxChannels)
    throw Error("sweepFace: inputs do not match " + std::to_string(count) + " channels of " +
                    std::to_string(size) + "x" + std::to_string(size) + " texels",
                Error::Kind::Runtime);
  gpu::Buffer in = floatBuffer(context, input.planar, "face channels");
  gpu::Buffer spreads = floatBuffer(context, input.spread, "face spread");
  gpu::Buffer table = floatBuffer(context, input.rows, "face sweep rows");
  gpu::Buffer tolerances = floatBuffer(context, input.tolerance, "face tolerances");
  const VkDeviceSize bytes = texels * sizeof(float);
  gpu::Buffer right(context, bytes, kStorage, "face right"),
      left(context, bytes, kStorage, "face left");
  gpu::Buffer rightPong(context, bytes, kStorage, "face right pong"),
      leftPong(context, bytes, kStorage, "face left pong");
  gpu::Buffer flags(context, texels * sizeof(std::uint32_t), kStorage, "face flags");
  const gpu::ComputePipeline& sweep = context.computePipeline(
      locshade_spv_face_sweep_comp, 7, sizeof(layout::FaceSweepPush), "face_sweep");
  const gpu::ComputePipeline& dilate = context.computePipeline(
      locshade_spv_bake_dilate_comp, 2, sizeof(layout::BakeTexelPush), "bake_dilate");
  layout::FaceSweepPush push{};
  push.params = {static_cast<float>(kPi / (kFaceSweepAngles - 1)),
                 static_cast<float>(kPi / (kFaceProbeAngles - 1)),
                 static_cast<float>(kElevationToleranceDegrees * kDegree),
                 static_cast<float>(input.threshold)};
  push.counts = {static_cast<std::uint32_t>(texels), static_cast<std::uint32_t>(count),
                 kFaceSweepAngles, kFaceProbeAngles};
  push.forward = glm::vec4(glm::vec3(input.head.forward), 0.0f);
  push.right = glm::vec4(glm::vec3(input.head.right), 0.0f);
  push.up = glm::vec4(glm::vec3(input.head.up), 0.0f);
  const ProbeElevations e = probeElevations(input.head);
  push.elevations = {static_cast<float>(input.head.elevation), static_cast<float>(e.above),
                     static_cast<float>(e.below), 0.0f};
  // each side's angles dilated between its buffer and a spare; the result
  // is where the last pass wrote
  gpu::Buffer* results[2] = {&right, &left};
  gpu::Buffer* spare[2] = {&rightPong, &leftPong};
  context.submit([&](VkCommandBuffer cb) {
    sweep.dispatch(cb, {&in, &spreads, &table, &tolerances, &right, &left, &flags}, &push,
                   gpu::groupsFor(texels, layout::kGroupSize));
    gpu::passBarrier(cb);
    layout::BakeTexelPush d{};
    d.counts = {size, size, 0, 0};
    for (int side = 0; side < 2; ++side) {
      for (std::uint32_t pass = 0; pass < input.dilation; ++pass) {
        dilate.dispatch(cb, {results[side], spare[side]}, &d,
                        gpu::groupsFor(texels, layout::kGroupSize));
        gpu::passBarrier(cb);
        std::swap(results[side], spare[side]);
      }
    }
  });
  FaceSweep out;
  const auto r = results[0]->as<float>(), l = results[1]->as<float>();
  out.right.assign(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(texels));
  out.left.assign(l.begin(), l.begin() + static_cast<std::ptrdiff_t>(texels));
  const auto f = flags.as<std::uint32_t>();
  out.flags.assign(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(texels));
  return out;
}

}  // namespace locshade::bake
