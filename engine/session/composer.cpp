#include "session/composer.h"

#include <algorithm>
#include <cassert>

#include "edit/light_keys.h"
#include "gpu/finite.h"
#include "shaders/blend_comp.h"
#include "shaders/layers_comp.h"

namespace locshade::session {

namespace layout = gpu::layout;

namespace {

float morphWeight(const FrameLayers& layers, const KeyRef& delta) {
  if (delta.instance >= layers.morphWeights.size()) return 0.0f;
  const std::vector<float>& w = layers.morphWeights[delta.instance];
  return static_cast<std::size_t>(delta.target) < w.size()
             ? w[static_cast<std::size_t>(delta.target)]
             : 0.0f;
}

}  // namespace

FrameLayers frameLayersAt(const scene::Scene& scene, const render::FrameState& state) {
  FrameLayers layers;
  for (const render::LightState& light : state.lights)
    layers.lightDirections.push_back(light.type == render::LightState::Type::Directional
                                         ? std::optional(light.direction)
                                         : std::nullopt);
  for (const scene::Instance& inst : scene.instances)
    layers.morphWeights.push_back(state.pose->weights[static_cast<std::size_t>(inst.node)]);
  return layers;
}

FrameComposer::FrameComposer(OffsetStore& store)
    : store_(store),
      context_(store.context()),
      frames_(store.instanceCount()),
      blend_(
          context_.computePipeline(locshade_spv_blend_comp, 3, sizeof(layout::BlendPush), "blend")),
      layersPass_(context_.computePipeline(locshade_spv_layers_comp, 3, sizeof(layout::LayersPush),
                                           "layers")) {}

std::uint32_t FrameComposer::columnStride() const {
  return static_cast<std::uint32_t>(std::max<std::size_t>(store_.columns().size(), 1));
}

std::array<std::int32_t, layout::kOffsetSlots> FrameComposer::slotColumns() const {
  std::array<std::int32_t, layout::kOffsetSlots> slotColumn;
  slotColumn.fill(-1);
  for (std::size_t c = 0; c < store_.columns().size(); ++c) {
    const edit::ColumnKey column = store_.columns().keys()[c];
    // Shot::checkLight admits only lights the renderer shades, so there are
    // at most kOffsetSlots columns, each a slot of its own.
    assert(column.light >= 0 && column.light < static_cast<int>(layout::kMaxLights));
    const int slot = 2 * column.light + (column.channel == edit::Channel::Specular ? 1 : 0);
    slotColumn[static_cast<std::size_t>(slot)] = static_cast<std::int32_t>(c);
  }
  return slotColumn;
}

std::vector<render::OffsetBinding> FrameComposer::blendFrame(int frame) {
  std::vector<render::OffsetBinding> bindings;
  const edit::KeyframeTimeline& timeline = store_.timeline();
  if (timeline.empty()) return bindings;
  bindings.resize(store_.instanceCount());
  const edit::BlendKey key = timeline.blendKey(frame);
  const std::array<std::int32_t, layout::kOffsetSlots> slotColumn = slotColumns();
  for (std::size_t i = 0; i < store_.instanceCount(); ++i) {
    if (!store_.edited(i)) continue;
    render::OffsetBinding& binding = bindings[i];
    binding.buffer = &store_.keys(i, key.a);
    // t == 0 (at a keyframe, before the first, after the last): key a is the
    // frame's offsets exactly
    binding.next = key.t != 0.0 ? &store_.keys(i, key.b) : nullptr;
    binding.weight = static_cast<float>(key.t);
    binding.columns = columnStride();
    binding.slotColumn = slotColumn;
  }
  return bindings;
}

std::vector<render::OffsetBinding> FrameComposer::blendFrame(int frame, const FrameLayers& layers) {
  if (!store_.layered()) return blendFrame(frame);
  std::vector<render::OffsetBinding> bindings(store_.instanceCount());
  const std::array<std::int32_t, layout::kOffsetSlots> slotColumn = slotColumns();
  std::vector<std::size_t> zero;
  const KeyWeights weights = lightKeyWeights(lightWeights(layers));  // once for every instance
  context_.submit([&](VkCommandBuffer cb) {
    for (std::size_t i = 0; i < store_.instanceCount(); ++i) {
      if (!store_.edited(i)) continue;
      gpu::Buffer& out = frames_[i];
      // made again when the layout changed (a column added or removed)
      if (out.size() != std::max<VkDeviceSize>(sizeof(float) * store_.floatsPerKeyframe(i), 16))
        out = store_.newBuffer(i);
      if (!recordCompose(cb, i, frame, layers, weights, out)) zero.push_back(i);
      render::OffsetBinding& binding = bindings[i];
      binding.buffer = &out;
      binding.next = nullptr;
      binding.weight = 0.0f;
      binding.columns = columnStride();
      binding.slotColumn = slotColumn;
    }
  });
  for (std::size_t i : zero) {
    gpu::Buffer& out = frames_[i];
    std::fill_n(out.as<float>().data(), out.size() / sizeof(float), 0.0f);
  }
  return bindings;
}

gpu::Buffer FrameComposer::compose(std::size_t instance, int frame, const FrameLayers& layers) {
  gpu::Buffer out = store_.newBuffer(instance);
  const KeyWeights weights = lightKeyWeights(lightWeights(layers));
  bool wrote = false;
  context_.submit([&](VkCommandBuffer cb) {
    wrote = recordCompose(cb, instance, frame, layers, weights, out);
  });
  if (!wrote) std::fill_n(out.as<float>().data(), out.size() / sizeof(float), 0.0f);
  return out;
}

gpu::Buffer FrameComposer::copyOf(const gpu::Buffer& buffer, std::size_t instance) const {
  gpu::Buffer copy = store_.newBuffer(instance);
  const auto from = buffer.as<const float>();
  std::copy_n(from.data(), std::min(from.size(), copy.size() / sizeof(float)),
              copy.as<float>().data());
  return copy;
}

void FrameComposer::addChange(gpu::Buffer& key, const gpu::Buffer& after, const gpu::Buffer& before,
                              std::size_t instance) {
  context_.submit(
      [&](VkCommandBuffer cb) { dispatchLayers(cb, after, before, key, instance, 2u, {}); });
}

std::vector<std::vector<double>> FrameComposer::lightWeights(const FrameLayers& layers) const {
  const std::vector<KeyRef>& keys = store_.lightKeys();
  std::vector<std::vector<double>> perLight(layout::kMaxLights,
                                            std::vector<double>(keys.size(), 0.0));
  for (std::size_t l = 0; l < perLight.size(); ++l) {
    if (l >= layers.lightDirections.size() || !layers.lightDirections[l]) continue;
    std::vector<glm::dvec3> directions;
    std::vector<std::size_t> which;
    for (std::size_t k = 0; k < keys.size(); ++k)
      if (keys[k].light == static_cast<int>(l)) {
        directions.push_back(keys[k].direction);
        which.push_back(k);
      }
    const std::vector<double> w = edit::lightKeyWeights(directions, *layers.lightDirections[l]);
    for (std::size_t j = 0; j < which.size(); ++j) perLight[l][which[j]] = w[j];
  }
  return perLight;
}

FrameComposer::KeyWeights FrameComposer::lightKeyWeights(
    const std::vector<std::vector<double>>& perLight) const {
  const std::vector<KeyRef>& keys = store_.lightKeys();
  KeyWeights weights(keys.size());
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const int light = keys[k].light;
    weights[k].fill(0.0f);
    for (std::size_t c = 0; c < store_.columns().size(); ++c)
      if (store_.columns().keys()[c].light == light)
        weights[k][c] = static_cast<float>(perLight[static_cast<std::size_t>(light)][k]);
  }
  return weights;
}

bool FrameComposer::recordLightKeys(VkCommandBuffer cb, std::size_t instance,
                                    const KeyWeights& weights, gpu::Buffer& out, bool wrote) const {
  for (std::size_t k = 0; k < weights.size(); ++k) {
    const auto& w = weights[k];
    if (std::all_of(w.begin(), w.end(), [](float x) { return x == 0.0f; })) continue;
    const gpu::Buffer& key = store_.lightKey(instance, k);
    dispatchLayers(cb, key, key, out, instance, wrote ? 1u : 0u, w);
    wrote = true;
  }
  return wrote;
}

void FrameComposer::dispatchLayers(VkCommandBuffer cb, const gpu::Buffer& a, const gpu::Buffer& b,
                                   gpu::Buffer& out, std::size_t instance, std::uint32_t mode,
                                   const std::array<float, layout::kOffsetSlots>& weights) const {
  layout::LayersPush push{};
  push.weights[0] = glm::vec4(weights[0], weights[1], weights[2], weights[3]);
  push.weights[1] = glm::vec4(weights[4], weights[5], weights[6], weights[7]);
  const auto floats = static_cast<std::uint32_t>(store_.floatsPerKeyframe(instance));
  push.counts = glm::uvec4(floats, columnStride(), mode, 0u);
  layersPass_.dispatch(cb, {&a, &b, &out}, &push, gpu::groupsFor(floats, layout::kGroupSize));
  gpu::passBarrier(cb);
}

void FrameComposer::recordBlend(VkCommandBuffer cb, const gpu::Buffer& a, const gpu::Buffer& b,
                                double t, gpu::Buffer& out, std::size_t instance) const {
  layout::BlendPush push{};
  push.params.x = static_cast<float>(t);
  push.counts.x = static_cast<std::uint32_t>(store_.floatsPerKeyframe(instance));
  blend_.dispatch(cb, {&a, &b, &out}, &push, gpu::groupsFor(push.counts.x, layout::kGroupSize));
}

bool FrameComposer::recordCompose(VkCommandBuffer cb, std::size_t instance, int frame,
                                  const FrameLayers& layers, const KeyWeights& weights,
                                  gpu::Buffer& out) const {
  assert(store_.edited(instance));
  bool wrote = false;
  if (!store_.timeline().empty()) {
    const edit::BlendKey key = store_.timeline().blendKey(frame);
    recordBlend(cb, store_.keys(instance, key.a), store_.keys(instance, key.b), key.t, out,
                instance);
    gpu::passBarrier(cb);
    wrote = true;
  }
  wrote = recordLightKeys(cb, instance, weights, out, wrote);
  const std::vector<KeyRef>& deltas = store_.deltas();
  for (std::size_t d = 0; d < deltas.size(); ++d) {
    if (deltas[d].instance != instance) continue;
    const float weight = morphWeight(layers, deltas[d]);
    if (weight == 0.0f) continue;  // no morph term: the delta adds nothing
    std::array<float, layout::kOffsetSlots> w;
    w.fill(weight);
    dispatchLayers(cb, store_.delta(d), store_.delta(d), out, instance, wrote ? 1u : 0u, w);
    wrote = true;
  }
  return wrote;
}

std::vector<std::pair<std::size_t, gpu::Buffer>> FrameComposer::timeSeeds(int frame) {
  std::vector<std::pair<std::size_t, gpu::Buffer>> seeds;
  const edit::KeyframeTimeline& timeline = store_.timeline();
  if (timeline.empty()) return seeds;  // the first keyframe starts at 0 everywhere
  const edit::BlendKey key = timeline.blendKey(frame);
  context_.submit([&](VkCommandBuffer cb) {
    for (std::size_t i = 0; i < store_.instanceCount(); ++i) {
      if (!store_.edited(i)) continue;
      gpu::Buffer seed = store_.newBuffer(i);
      recordBlend(cb, store_.keys(i, key.a), store_.keys(i, key.b), key.t, seed, i);
      seeds.emplace_back(i, std::move(seed));
    }
    gpu::passBarrier(cb);
  });
  for (const auto& [i, seed] : seeds)
    gpu::checkFinite(
        context_, seed, store_.floatsPerKeyframe(i),
        "blend (keyframe " + std::to_string(frame) + " seed, instance " + std::to_string(i) + ")",
        columnStride());
  return seeds;
}

std::vector<std::pair<std::size_t, gpu::Buffer>> FrameComposer::lightSeeds(int light,
                                                                           glm::dvec3 direction) {
  std::vector<std::pair<std::size_t, gpu::Buffer>> seeds;
  FrameLayers at;
  at.lightDirections.assign(layout::kMaxLights, std::nullopt);
  at.lightDirections[static_cast<std::size_t>(light)] = direction;
  const KeyWeights weights = lightKeyWeights(lightWeights(at));
  context_.submit([&](VkCommandBuffer cb) {
    for (std::size_t i = 0; i < store_.instanceCount(); ++i) {
      if (!store_.edited(i)) continue;
      gpu::Buffer seed = store_.newBuffer(i);
      if (!recordLightKeys(cb, i, weights, seed, false))
        std::fill_n(seed.as<float>().data(), seed.size() / sizeof(float), 0.0f);
      seeds.emplace_back(i, std::move(seed));
    }
  });
  for (const auto& [i, seed] : seeds)
    gpu::checkFinite(context_, seed, store_.floatsPerKeyframe(i),
                     "layers (light key seed, instance " + std::to_string(i) + ")", columnStride());
  return seeds;
}

}  // namespace locshade::session
