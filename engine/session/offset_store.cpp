#include "session/offset_store.h"

#include <algorithm>
#include <array>
#include <cassert>

#include "gpu/finite.h"
#include "shaders/blend_comp.h"
#include "shaders/columns_comp.h"
#include "shaders/layout.h"

namespace locshade::session {

namespace layout = gpu::layout;

OffsetStore::OffsetStore(gpu::Context& context, std::vector<std::uint32_t> vertexCounts)
    : context_(context),
      vertexCounts_(std::move(vertexCounts)),
      instances_(vertexCounts_.size()),
      blend_(
          context.computePipeline(locshade_spv_blend_comp, 3, sizeof(layout::BlendPush), "blend")),
      columnsPass_(context.computePipeline(locshade_spv_columns_comp, 2,
                                           sizeof(layout::ColumnsPush), "columns")) {}

OffsetStore::~OffsetStore() = default;

std::size_t OffsetStore::floatsPerKeyframe(std::size_t instance) const {
  return std::size_t{vertexCounts_[instance]} * std::max<std::size_t>(columns_.size(), 1);
}

gpu::Buffer& OffsetStore::keys(std::size_t instance, std::size_t k) {
  assert(edited(instance) && k < timeline_.size());
  return instances_[instance]->keys[k];
}

const gpu::Buffer& OffsetStore::keys(std::size_t instance, std::size_t k) const {
  assert(edited(instance) && k < timeline_.size());
  return instances_[instance]->keys[k];
}

std::vector<float> OffsetStore::keyframeOffsets(std::size_t instance, std::size_t k) const {
  if (!edited(instance)) return {};
  const auto data = keys(instance, k).as<float>();
  return {data.begin(), data.end()};
}

gpu::Buffer OffsetStore::newKeyBuffer(std::size_t instance, std::size_t columns) const {
  const std::size_t floats =
      std::size_t{vertexCounts_[instance]} * std::max<std::size_t>(columns, 1);
  // at least 16 bytes: Vulkan buffers may not be empty
  // a vertex buffer too: the raster pass fetches keyframes directly (blendFrame)
  return gpu::Buffer(context_, std::max<VkDeviceSize>(sizeof(float) * floats, 16),
                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                     "keyframe");
}

const gpu::Buffer* OffsetStore::PendingKeyframe::seedOf(std::size_t instance) const {
  for (const auto& [i, buffer] : buffers)
    if (i == instance) return &buffer;
  return nullptr;
}

OffsetStore::PendingKeyframe OffsetStore::prepareKeyframe(int frame) {
  assert(!timeline_.find(frame));
  PendingKeyframe pending;
  pending.frame = frame;
  if (timeline_.empty()) return pending;  // the first keyframe starts at 0 everywhere
  const edit::BlendKey key = timeline_.blendKey(frame);
  context_.submit([&](VkCommandBuffer cb) {
    for (std::size_t i = 0; i < instances_.size(); ++i) {
      if (!instances_[i]) continue;
      gpu::Buffer seed = newKeyBuffer(i, columns_.size());
      layout::BlendPush push{};
      push.params.x = static_cast<float>(key.t);
      push.counts.x = static_cast<std::uint32_t>(floatsPerKeyframe(i));
      blend_.dispatch(cb, {&instances_[i]->keys[key.a], &instances_[i]->keys[key.b], &seed}, &push,
                      gpu::groupsFor(push.counts.x, layout::kGroupSize));
      pending.buffers.emplace_back(i, std::move(seed));
    }
    gpu::passBarrier(cb);
  });
  for (const auto& [i, seed] : pending.buffers)
    gpu::checkFinite(
        context_, seed, floatsPerKeyframe(i),
        "blend (keyframe " + std::to_string(frame) + " seed, instance " + std::to_string(i) + ")",
        std::max<std::size_t>(columns_.size(), 1));
  return pending;
}

std::size_t OffsetStore::insertKeyframe(PendingKeyframe pending) {
  const std::size_t k = timeline_.insert(pending.frame);
  for (std::size_t i = 0; i < instances_.size(); ++i) {
    if (!instances_[i]) continue;
    auto it = std::find_if(pending.buffers.begin(), pending.buffers.end(),
                           [&](const auto& entry) { return entry.first == i; });
    assert(it != pending.buffers.end() || timeline_.size() == 1);
    gpu::Buffer buffer;
    if (it != pending.buffers.end()) {
      buffer = std::move(it->second);
    } else {
      buffer = newKeyBuffer(i, columns_.size());
      std::fill_n(buffer.as<float>().data(), buffer.size() / sizeof(float), 0.0f);
    }
    auto& keys = instances_[i]->keys;
    keys.insert(keys.begin() + static_cast<std::ptrdiff_t>(k), std::move(buffer));
  }
  return k;
}

OffsetStore::PendingKeyframe OffsetStore::removeKeyframe(std::size_t k) {
  PendingKeyframe removed;
  removed.frame = timeline_.frames()[k];
  for (std::size_t i = 0; i < instances_.size(); ++i) {
    if (!instances_[i]) continue;
    auto& keys = instances_[i]->keys;
    removed.buffers.emplace_back(i, std::move(keys[k]));
    keys.erase(keys.begin() + static_cast<std::ptrdiff_t>(k));
  }
  timeline_.erase(k);
  return removed;
}

void OffsetStore::relayout(std::size_t columnsIn, std::size_t columnsOut) {
  std::vector<std::pair<std::size_t, std::vector<gpu::Buffer>>> out;
  context_.submit([&](VkCommandBuffer cb) {
    for (std::size_t i = 0; i < instances_.size(); ++i) {
      if (!instances_[i]) continue;
      std::vector<gpu::Buffer> buffers;
      for (const gpu::Buffer& in : instances_[i]->keys) {
        gpu::Buffer b = newKeyBuffer(i, columnsOut);
        layout::ColumnsPush push{};
        push.counts = glm::uvec4(vertexCounts_[i], static_cast<std::uint32_t>(columnsIn),
                                 static_cast<std::uint32_t>(columnsOut), 0u);
        columnsPass_.dispatch(
            cb, {&in, &b}, &push,
            gpu::groupsFor(std::uint64_t{vertexCounts_[i]} * columnsOut, layout::kGroupSize));
        buffers.push_back(std::move(b));
      }
      out.emplace_back(i, std::move(buffers));
    }
    gpu::passBarrier(cb);
  });
  for (auto& [i, buffers] : out) instances_[i]->keys = std::move(buffers);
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
  auto e = std::make_unique<Instance>();
  for (std::size_t k = 0; k < timeline_.size(); ++k) {
    gpu::Buffer b = newKeyBuffer(instance, columns_.size());
    std::fill_n(b.as<float>().data(), b.size() / sizeof(float), 0.0f);
    e->keys.push_back(std::move(b));
  }
  instances_[instance] = std::move(e);
}

void OffsetStore::removeInstance(std::size_t instance) {
  assert(edited(instance));
  instances_[instance].reset();
}

std::vector<render::OffsetBinding> OffsetStore::blendFrame(int frame) {
  std::vector<render::OffsetBinding> bindings;
  if (timeline_.empty()) return bindings;
  bindings.resize(instances_.size());
  const edit::BlendKey key = timeline_.blendKey(frame);
  std::array<std::int32_t, layout::kOffsetSlots> slotColumn;
  slotColumn.fill(-1);
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const edit::ColumnKey column = columns_.keys()[c];
    // Shot::checkLight admits only lights the renderer shades, so there are
    // at most kOffsetSlots columns, each a slot of its own.
    assert(column.light >= 0 && column.light < static_cast<int>(layout::kMaxLights));
    const int slot = 2 * column.light + (column.channel == edit::Channel::Specular ? 1 : 0);
    slotColumn[static_cast<std::size_t>(slot)] = static_cast<std::int32_t>(c);
  }
  for (std::size_t i = 0; i < instances_.size(); ++i) {
    if (!instances_[i]) continue;
    render::OffsetBinding& binding = bindings[i];
    binding.buffer = &instances_[i]->keys[key.a];
    // t == 0 (at a keyframe, before the first, after the last): key a is the
    // frame's offsets exactly
    binding.next = key.t != 0.0 ? &instances_[i]->keys[key.b] : nullptr;
    binding.weight = static_cast<float>(key.t);
    binding.columns = static_cast<std::uint32_t>(std::max<std::size_t>(columns_.size(), 1));
    binding.slotColumn = slotColumn;
  }
  return bindings;
}

}  // namespace locshade::session
