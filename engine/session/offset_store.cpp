#include "session/offset_store.h"

#include <algorithm>
#include <cassert>

#include "shaders/columns_comp.h"
#include "shaders/layout.h"

namespace locshade::session {

namespace layout = gpu::layout;

OffsetStore::OffsetStore(gpu::Context& context, std::vector<std::uint32_t> vertexCounts)
    : context_(context),
      vertexCounts_(std::move(vertexCounts)),
      edited_(vertexCounts_.size(), false),
      time_(*this, vertexCounts_.size()),
      lights_(*this, vertexCounts_.size()),
      deltas_(*this),
      columnsPass_(context.computePipeline(locshade_spv_columns_comp, 2,
                                           sizeof(layout::ColumnsPush), "columns")) {}

OffsetStore::~OffsetStore() = default;

std::size_t OffsetStore::floatsPerKeyframe(std::size_t instance) const {
  return std::size_t{vertexCounts_[instance]} * std::max<std::size_t>(columns_.size(), 1);
}

gpu::Buffer OffsetStore::newBuffer(std::size_t instance) const {
  return newBuffer(instance, columns_.size());
}

std::uint64_t OffsetStore::bytes() const {
  std::uint64_t floats = 0;
  for (std::size_t i = 0; i < edited_.size(); ++i)
    if (edited_[i]) floats += (time_.size() + lights_.size()) * floatsPerKeyframe(i);
  for (const KeyRef& d : deltas_.keys()) floats += floatsPerKeyframe(d.instance);
  return floats * sizeof(float);
}

gpu::Buffer OffsetStore::newBuffer(std::size_t instance, std::size_t columns) const {
  const std::size_t floats =
      std::size_t{vertexCounts_[instance]} * std::max<std::size_t>(columns, 1);
  // at least 16 bytes: Vulkan buffers may not be empty
  // a vertex buffer too: the raster pass fetches keyframes directly (blendFrame)
  return gpu::Buffer(context_, std::max<VkDeviceSize>(sizeof(float) * floats, 16),
                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                     "keyframe");
}

gpu::Buffer OffsetStore::zeroBuffer(std::size_t instance) const {
  gpu::Buffer b = newBuffer(instance);
  std::fill_n(b.as<float>().data(), b.size() / sizeof(float), 0.0f);
  return b;
}

KeyTrack& OffsetStore::track(edit::KeyKind kind) {
  switch (kind) {
    case edit::KeyKind::Light:
      return lights_;
    case edit::KeyKind::Expression:
      return deltas_;
    case edit::KeyKind::Time:
      break;
  }
  return time_;
}

const KeyTrack& OffsetStore::track(edit::KeyKind kind) const {
  return const_cast<OffsetStore&>(*this).track(kind);
}

std::vector<float> OffsetStore::keyframeOffsets(std::size_t instance, std::size_t k) const {
  if (!edited(instance)) return {};
  const auto data = keys(instance, k).as<float>();
  return {data.begin(), data.end()};
}

std::vector<float> OffsetStore::lightKeyOffsets(std::size_t instance, std::size_t k) const {
  if (!edited(instance)) return {};
  const auto data = lightKey(instance, k).as<float>();
  return {data.begin(), data.end()};
}

std::vector<float> OffsetStore::deltaOffsets(std::size_t d) const {
  const auto data = delta(d).as<float>();
  return {data.begin(), data.end()};
}

void OffsetStore::relayout(std::size_t columnsIn, std::size_t columnsOut) {
  // every key buffer of every track, re-laid out in place of the old
  std::vector<std::pair<std::size_t, gpu::Buffer*>> targets;
  for (KeyTrack* t : std::initializer_list<KeyTrack*>{&time_, &lights_, &deltas_})
    t->forEachBuffer([&](std::size_t i, gpu::Buffer& b) { targets.emplace_back(i, &b); });
  std::vector<gpu::Buffer> out;
  context_.submit([&](VkCommandBuffer cb) {
    for (const auto& [i, target] : targets) {
      gpu::Buffer b = newBuffer(i, columnsOut);
      layout::ColumnsPush push{};
      push.counts = glm::uvec4(vertexCounts_[i], static_cast<std::uint32_t>(columnsIn),
                               static_cast<std::uint32_t>(columnsOut), 0u);
      columnsPass_.dispatch(
          cb, {target, &b}, &push,
          gpu::groupsFor(std::uint64_t{vertexCounts_[i]} * columnsOut, layout::kGroupSize));
      out.push_back(std::move(b));
    }
    gpu::passBarrier(cb);
  });
  for (std::size_t n = 0; n < targets.size(); ++n) *targets[n].second = std::move(out[n]);
}

std::uint32_t OffsetStore::addColumn(edit::ColumnKey key) {
  const std::size_t before = columns_.size();
  // a store with no column yet still holds one (zero) float per vertex
  if (before > 0) relayout(before, before + 1);
  return columns_.add(key);
}

void OffsetStore::removeLastColumn() {
  const std::size_t before = columns_.size();
  if (before > 1) relayout(before, before - 1);
  columns_.removeLast();
}

void OffsetStore::addInstance(std::size_t instance) {
  assert(!edited(instance));
  edited_[instance] = true;
  time_.addInstance(instance);
  lights_.addInstance(instance);
  deltas_.addInstance(instance);
}

void OffsetStore::removeInstance(std::size_t instance) {
  assert(edited(instance));
  time_.removeInstance(instance);
  lights_.removeInstance(instance);
  deltas_.removeInstance(instance);
  edited_[instance] = false;
}

}  // namespace locshade::session
