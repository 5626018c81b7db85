#include "session/offset_store.h"

#include <algorithm>
#include <array>
#include <cassert>

#include "edit/light_keys.h"
#include "gpu/finite.h"
#include "shaders/blend_comp.h"
#include "shaders/columns_comp.h"
#include "shaders/layers_comp.h"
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
                                           sizeof(layout::ColumnsPush), "columns")),
      layersPass_(context.computePipeline(locshade_spv_layers_comp, 3, sizeof(layout::LayersPush),
                                          "layers")) {}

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
  // every key buffer of every layer, re-laid out in place of the old
  std::vector<gpu::Buffer*> targets;
  std::vector<std::size_t> owners;
  for (std::size_t i = 0; i < instances_.size(); ++i) {
    if (!instances_[i]) continue;
    for (gpu::Buffer& b : instances_[i]->keys) targets.push_back(&b), owners.push_back(i);
    for (gpu::Buffer& b : instances_[i]->lightKeys) targets.push_back(&b), owners.push_back(i);
    instances_[i]->frame = {};  // made again at the next layered frame
  }
  for (std::size_t d = 0; d < deltas_.size(); ++d)
    targets.push_back(&deltaBuffers_[d]), owners.push_back(deltas_[d].instance);
  std::vector<gpu::Buffer> out;
  context_.submit([&](VkCommandBuffer cb) {
    for (std::size_t n = 0; n < targets.size(); ++n) {
      const std::size_t i = owners[n];
      gpu::Buffer b = newKeyBuffer(i, columnsOut);
      layout::ColumnsPush push{};
      push.counts = glm::uvec4(vertexCounts_[i], static_cast<std::uint32_t>(columnsIn),
                               static_cast<std::uint32_t>(columnsOut), 0u);
      columnsPass_.dispatch(
          cb, {targets[n], &b}, &push,
          gpu::groupsFor(std::uint64_t{vertexCounts_[i]} * columnsOut, layout::kGroupSize));
      out.push_back(std::move(b));
    }
    gpu::passBarrier(cb);
  });
  for (std::size_t n = 0; n < targets.size(); ++n) *targets[n] = std::move(out[n]);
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
  const auto zero = [&] {
    gpu::Buffer b = newKeyBuffer(instance, columns_.size());
    std::fill_n(b.as<float>().data(), b.size() / sizeof(float), 0.0f);
    return b;
  };
  for (std::size_t k = 0; k < timeline_.size(); ++k) e->keys.push_back(zero());
  for (std::size_t k = 0; k < lightKeys_.size(); ++k) e->lightKeys.push_back(zero());
  instances_[instance] = std::move(e);
}

void OffsetStore::removeInstance(std::size_t instance) {
  assert(edited(instance));
  assert(std::none_of(deltas_.begin(), deltas_.end(),
                      [&](const DeltaId& d) { return d.instance == instance; }));
  instances_[instance].reset();
}

std::vector<render::OffsetBinding> OffsetStore::blendFrame(int frame) {
  std::vector<render::OffsetBinding> bindings;
  if (timeline_.empty()) return bindings;
  bindings.resize(instances_.size());
  const edit::BlendKey key = timeline_.blendKey(frame);
  const std::array<std::int32_t, layout::kOffsetSlots> slotColumn = slotColumns();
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

std::array<std::int32_t, layout::kOffsetSlots> OffsetStore::slotColumns() const {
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
  return slotColumn;
}

// ---- light keys and expression deltas ----

std::optional<std::size_t> OffsetStore::findLightKey(int light, glm::dvec3 direction) const {
  for (std::size_t k = 0; k < lightKeys_.size(); ++k)
    if (lightKeys_[k].light == light && lightKeys_[k].direction == direction) return k;
  return std::nullopt;
}

std::optional<std::size_t> OffsetStore::findDelta(DeltaId id) const {
  for (std::size_t d = 0; d < deltas_.size(); ++d)
    if (deltas_[d] == id) return d;
  return std::nullopt;
}

gpu::Buffer& OffsetStore::lightKey(std::size_t instance, std::size_t k) {
  assert(edited(instance) && k < lightKeys_.size());
  return instances_[instance]->lightKeys[k];
}

const gpu::Buffer& OffsetStore::lightKey(std::size_t instance, std::size_t k) const {
  assert(edited(instance) && k < lightKeys_.size());
  return instances_[instance]->lightKeys[k];
}

gpu::Buffer& OffsetStore::delta(std::size_t d) {
  return deltaBuffers_.at(d);
}

const gpu::Buffer& OffsetStore::delta(std::size_t d) const {
  return deltaBuffers_.at(d);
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

std::vector<std::vector<double>> OffsetStore::lightWeights(const FrameLayers& layers) const {
  std::vector<std::vector<double>> perLight(layout::kMaxLights,
                                            std::vector<double>(lightKeys_.size(), 0.0));
  for (std::size_t l = 0; l < perLight.size(); ++l) {
    if (l >= layers.lightDirections.size() || !layers.lightDirections[l]) continue;
    std::vector<glm::dvec3> directions;
    std::vector<std::size_t> which;
    for (std::size_t k = 0; k < lightKeys_.size(); ++k)
      if (lightKeys_[k].light == static_cast<int>(l)) {
        directions.push_back(lightKeys_[k].direction);
        which.push_back(k);
      }
    const std::vector<double> w = edit::lightKeyWeights(directions, *layers.lightDirections[l]);
    for (std::size_t j = 0; j < which.size(); ++j) perLight[l][which[j]] = w[j];
  }
  return perLight;
}

OffsetStore::KeyWeights OffsetStore::lightKeyWeights(
    const std::vector<std::vector<double>>& perLight) const {
  KeyWeights weights(lightKeys_.size());
  for (std::size_t k = 0; k < lightKeys_.size(); ++k) {
    const int light = lightKeys_[k].light;
    weights[k].fill(0.0f);
    for (std::size_t c = 0; c < columns_.size(); ++c)
      if (columns_.keys()[c].light == light)
        weights[k][c] = static_cast<float>(perLight[static_cast<std::size_t>(light)][k]);
  }
  return weights;
}

bool OffsetStore::recordLightKeys(VkCommandBuffer cb, std::size_t instance,
                                  const KeyWeights& weights, gpu::Buffer& out, bool wrote) const {
  const Instance& e = *instances_[instance];
  for (std::size_t k = 0; k < lightKeys_.size(); ++k) {
    const auto& w = weights[k];
    if (std::all_of(w.begin(), w.end(), [](float x) { return x == 0.0f; })) continue;
    dispatchLayers(cb, e.lightKeys[k], e.lightKeys[k], out, instance, wrote ? 1u : 0u, w);
    wrote = true;
  }
  return wrote;
}

void OffsetStore::dispatchLayers(VkCommandBuffer cb, const gpu::Buffer& a, const gpu::Buffer& b,
                                 gpu::Buffer& out, std::size_t instance, std::uint32_t mode,
                                 const std::array<float, layout::kOffsetSlots>& weights) const {
  layout::LayersPush push{};
  push.weights[0] = glm::vec4(weights[0], weights[1], weights[2], weights[3]);
  push.weights[1] = glm::vec4(weights[4], weights[5], weights[6], weights[7]);
  const auto floats = static_cast<std::uint32_t>(floatsPerKeyframe(instance));
  push.counts = glm::uvec4(
      floats, static_cast<std::uint32_t>(std::max<std::size_t>(columns_.size(), 1)), mode, 0u);
  layersPass_.dispatch(cb, {&a, &b, &out}, &push, gpu::groupsFor(floats, layout::kGroupSize));
  gpu::passBarrier(cb);
}

OffsetStore::PendingLightKey OffsetStore::prepareLightKey(LightKeyId id) {
  assert(!findLightKey(id.light, id.direction));
  PendingLightKey pending;
  pending.id = id;
  FrameLayers at;
  at.lightDirections.assign(layout::kMaxLights, std::nullopt);
  at.lightDirections[static_cast<std::size_t>(id.light)] = id.direction;
  const KeyWeights weights = lightKeyWeights(lightWeights(at));
  context_.submit([&](VkCommandBuffer cb) {
    for (std::size_t i = 0; i < instances_.size(); ++i) {
      if (!instances_[i]) continue;
      gpu::Buffer seed = newKeyBuffer(i, columns_.size());
      if (!recordLightKeys(cb, i, weights, seed, false))
        std::fill_n(seed.as<float>().data(), seed.size() / sizeof(float), 0.0f);
      pending.buffers.emplace_back(i, std::move(seed));
    }
  });
  for (const auto& [i, seed] : pending.buffers)
    gpu::checkFinite(context_, seed, floatsPerKeyframe(i),
                     "layers (light key seed, instance " + std::to_string(i) + ")",
                     std::max<std::size_t>(columns_.size(), 1));
  return pending;
}

std::size_t OffsetStore::insertLightKey(PendingLightKey pending) {
  for (std::size_t i = 0; i < instances_.size(); ++i) {
    if (!instances_[i]) continue;
    auto it = std::find_if(pending.buffers.begin(), pending.buffers.end(),
                           [&](const auto& entry) { return entry.first == i; });
    assert(it != pending.buffers.end());
    instances_[i]->lightKeys.push_back(std::move(it->second));
  }
  lightKeys_.push_back(pending.id);
  return lightKeys_.size() - 1;
}

OffsetStore::PendingLightKey OffsetStore::removeLightKey(std::size_t k) {
  PendingLightKey removed;
  removed.id = lightKeys_.at(k);
  assert(k + 1 == lightKeys_.size());  // undo removes the newest key
  for (std::size_t i = 0; i < instances_.size(); ++i) {
    if (!instances_[i]) continue;
    auto& keys = instances_[i]->lightKeys;
    removed.buffers.emplace_back(i, std::move(keys[k]));
    keys.erase(keys.begin() + static_cast<std::ptrdiff_t>(k));
  }
  lightKeys_.erase(lightKeys_.begin() + static_cast<std::ptrdiff_t>(k));
  return removed;
}

std::size_t OffsetStore::addDelta(DeltaId id) {
  assert(edited(id.instance) && !findDelta(id));
  gpu::Buffer b = newKeyBuffer(id.instance, columns_.size());
  std::fill_n(b.as<float>().data(), b.size() / sizeof(float), 0.0f);
  deltas_.push_back(id);
  deltaBuffers_.push_back(std::move(b));
  return deltas_.size() - 1;
}

void OffsetStore::removeDelta(std::size_t d) {
  assert(d + 1 == deltas_.size());  // undo removes the newest delta
  deltas_.erase(deltas_.begin() + static_cast<std::ptrdiff_t>(d));
  deltaBuffers_.erase(deltaBuffers_.begin() + static_cast<std::ptrdiff_t>(d));
}

namespace {

float morphWeight(const FrameLayers& layers, DeltaId id) {
  if (id.instance >= layers.morphWeights.size()) return 0.0f;
  const std::vector<float>& w = layers.morphWeights[id.instance];
  return static_cast<std::size_t>(id.target) < w.size() ? w[static_cast<std::size_t>(id.target)]
                                                        : 0.0f;
}

}  // namespace

bool OffsetStore::recordCompose(VkCommandBuffer cb, std::size_t instance, int frame,
                                const FrameLayers& layers, const KeyWeights& weights,
                                gpu::Buffer& out) const {
  assert(edited(instance));
  const Instance& e = *instances_[instance];
  bool wrote = false;
  if (!timeline_.empty()) {
    const edit::BlendKey key = timeline_.blendKey(frame);
    layout::BlendPush push{};
    push.params.x = static_cast<float>(key.t);
    push.counts.x = static_cast<std::uint32_t>(floatsPerKeyframe(instance));
    blend_.dispatch(cb, {&e.keys[key.a], &e.keys[key.b], &out}, &push,
                    gpu::groupsFor(push.counts.x, layout::kGroupSize));
    gpu::passBarrier(cb);
    wrote = true;
  }
  wrote = recordLightKeys(cb, instance, weights, out, wrote);
  for (std::size_t d = 0; d < deltas_.size(); ++d) {
    if (deltas_[d].instance != instance) continue;
    const float weight = morphWeight(layers, deltas_[d]);
    if (weight == 0.0f) continue;  // no morph term: the delta adds nothing
    std::array<float, layout::kOffsetSlots> w;
    w.fill(weight);
    dispatchLayers(cb, deltaBuffers_[d], deltaBuffers_[d], out, instance, wrote ? 1u : 0u, w);
    wrote = true;
  }
  return wrote;
}

gpu::Buffer OffsetStore::compose(std::size_t instance, int frame, const FrameLayers& layers) {
  gpu::Buffer out = newKeyBuffer(instance, columns_.size());
  const KeyWeights weights = lightKeyWeights(lightWeights(layers));
  bool wrote = false;
  context_.submit([&](VkCommandBuffer cb) {
    wrote = recordCompose(cb, instance, frame, layers, weights, out);
  });
  if (!wrote) std::fill_n(out.as<float>().data(), out.size() / sizeof(float), 0.0f);
  return out;
}

gpu::Buffer OffsetStore::copyOf(const gpu::Buffer& buffer, std::size_t instance) const {
  gpu::Buffer copy = newKeyBuffer(instance, columns_.size());
  const auto from = buffer.as<const float>();
  std::copy_n(from.data(), std::min(from.size(), copy.size() / sizeof(float)),
              copy.as<float>().data());
  return copy;
}

void OffsetStore::addChange(gpu::Buffer& key, const gpu::Buffer& after, const gpu::Buffer& before,
                            std::size_t instance) {
  context_.submit(
      [&](VkCommandBuffer cb) { dispatchLayers(cb, after, before, key, instance, 2u, {}); });
}

std::vector<render::OffsetBinding> OffsetStore::blendFrame(int frame, const FrameLayers& layers) {
  if (!layered()) return blendFrame(frame);
  std::vector<render::OffsetBinding> bindings(instances_.size());
  const std::array<std::int32_t, layout::kOffsetSlots> slotColumn = slotColumns();
  std::vector<std::size_t> zero;
  const KeyWeights weights = lightKeyWeights(lightWeights(layers));  // once for every instance
  context_.submit([&](VkCommandBuffer cb) {
    for (std::size_t i = 0; i < instances_.size(); ++i) {
      if (!instances_[i]) continue;
      gpu::Buffer& out = instances_[i]->frame;
      if (out.size() != std::max<VkDeviceSize>(sizeof(float) * floatsPerKeyframe(i), 16))
        out = newKeyBuffer(i, columns_.size());
      if (!recordCompose(cb, i, frame, layers, weights, out)) zero.push_back(i);
      render::OffsetBinding& binding = bindings[i];
      binding.buffer = &out;
      binding.next = nullptr;
      binding.weight = 0.0f;
      binding.columns = static_cast<std::uint32_t>(std::max<std::size_t>(columns_.size(), 1));
      binding.slotColumn = slotColumn;
    }
  });
  for (std::size_t i : zero) {
    gpu::Buffer& out = instances_[i]->frame;
    std::fill_n(out.as<float>().data(), out.size() / sizeof(float), 0.0f);
  }
  return bindings;
}

double OffsetStore::composeReference(std::size_t instance, int frame, const FrameLayers& layers,
                                     const std::vector<std::vector<double>>& perLight,
                                     std::uint32_t vertex, std::uint32_t column) const {
  if (!edited(instance) || column >= columns_.size()) return 0.0;
  const std::size_t at = std::size_t{vertex} * columns_.size() + column;
  double sum = 0.0;
  const Instance& e = *instances_[instance];
  if (!timeline_.empty()) {
    const edit::BlendKey key = timeline_.blendKey(frame);
    sum = edit::blendOffset(e.keys[key.a].as<const float>()[at],
                            e.keys[key.b].as<const float>()[at], key.t);
  }
  const int light = columns_.keys()[column].light;
  for (std::size_t k = 0; k < lightKeys_.size(); ++k)
    if (lightKeys_[k].light == light)
      sum += perLight[static_cast<std::size_t>(light)][k] *
             double(e.lightKeys[k].as<const float>()[at]);
  for (std::size_t d = 0; d < deltas_.size(); ++d)
    if (deltas_[d].instance == instance)
      sum +=
          double(morphWeight(layers, deltas_[d])) * double(deltaBuffers_[d].as<const float>()[at]);
  return sum;
}

}  // namespace locshade::session
