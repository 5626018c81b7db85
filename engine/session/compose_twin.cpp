#include "session/compose_twin.h"

namespace locshade::session {

double composeTwin(const OffsetStore& store, std::size_t instance, int frame,
                   const FrameLayers& layers, const std::vector<std::vector<double>>& perLight,
                   std::uint32_t vertex, std::uint32_t column) {
  if (!store.edited(instance) || column >= store.columns().size()) return 0.0;
  const std::size_t at = std::size_t{vertex} * store.columns().size() + column;
  double sum = 0.0;
  if (!store.timeline().empty()) {
    const edit::BlendKey key = store.timeline().blendKey(frame);
    sum = edit::blendOffset(store.keys(instance, key.a).as<const float>()[at],
                            store.keys(instance, key.b).as<const float>()[at], key.t);
  }
  const int light = store.columns().keys()[column].light;
  const std::vector<KeyRef>& keys = store.lightKeys();
  for (std::size_t k = 0; k < keys.size(); ++k)
    if (keys[k].light == light)
      sum += perLight[static_cast<std::size_t>(light)][k] *
             double(store.lightKey(instance, k).as<const float>()[at]);
  const std::vector<KeyRef>& deltas = store.deltas();
  for (std::size_t d = 0; d < deltas.size(); ++d) {
    if (deltas[d].instance != instance) continue;
    const std::vector<float>* w = deltas[d].instance < layers.morphWeights.size()
                                      ? &layers.morphWeights[deltas[d].instance]
                                      : nullptr;
    const double weight = w && static_cast<std::size_t>(deltas[d].target) < w->size()
                              ? double((*w)[static_cast<std::size_t>(deltas[d].target)])
                              : 0.0;
    sum += weight * double(store.delta(d).as<const float>()[at]);
  }
  return sum;
}

}  // namespace locshade::session
