#pragma once
// The fp64 twin of the frame composer (session/composer.h: shaders/blend.comp
// and shaders/layers.comp summed per frame), for the tests: the same sum of
// the three layers, each key value read from the store's buffers and every
// product and sum in double.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "session/composer.h"
#include "session/offset_store.h"

namespace locshade::session {

// The frame's offset of instance `instance`, column `column`, glTF vertex
// `vertex`: blendOffset of the keyframes around `frame` + Σ_k w_k·light key
// k (keys of the column's light; perLight: FrameComposer::lightWeights) +
// Σ_d m_d·delta d (the instance's deltas, m_d its morph weight in `layers`).
// 0 for an unedited instance or a column the store does not have.
double composeTwin(const OffsetStore& store, std::size_t instance, int frame,
                   const FrameLayers& layers, const std::vector<std::vector<double>>& perLight,
                   std::uint32_t vertex, std::uint32_t column);

}  // namespace locshade::session
