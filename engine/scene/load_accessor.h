#pragma once
// Internal to scene::load: decoding accessors (dense and sparse) with every
// reference, byte range and float checked.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "scene/load_context.h"

namespace locshade::scene::detail {

// Which component types (and `normalized` flags) an accessor may use.
enum class ComponentRule {
  Float,         // FLOAT
  FloatOrUnorm,  // FLOAT, or normalized UNSIGNED_BYTE / UNSIGNED_SHORT (uvs, skin weights)
  FloatOrNorm,   // FLOAT, or normalized [UNSIGNED_]BYTE / [UNSIGNED_]SHORT (animation outputs)
  Index,         // UNSIGNED_BYTE / UNSIGNED_SHORT / UNSIGNED_INT, not normalized
  Joint,         // UNSIGNED_BYTE / UNSIGNED_SHORT, not normalized
};

// Accepts SCALAR, VEC3 or VEC4 (animation outputs, whose type the channel fixes).
inline constexpr int kAnyOutputType = -1;

struct AccessorValues {
  std::size_t count = 0;       // elements
  int components = 0;          // per element (1 SCALAR ... 16 MAT4)
  int componentType = 0;       // TINYGLTF_COMPONENT_TYPE_*
  std::vector<double> values;  // count * components; normalized integers mapped to [0,1]/[-1,1]
};

// The bytes of bufferView `index` (referenced from `where`), checked to lie
// inside its buffer.
std::span<const unsigned char> bufferViewBytes(const LoadContext& ctx, int index,
                                               const std::string& where);

// Checks, before anything is decoded, that the accessors without a
// bufferView (zeros, then sparse values) hold at most kMaxTotalAccessorValues
// values in all.
void checkAccessorTotal(const LoadContext& ctx);

// The byte-range and value-cap checks of readAccessor, without decoding
// (for counting what a file declares before anything is decoded); returns
// count * components.
std::uint64_t checkAccessorSize(const LoadContext& ctx, int index, const std::string& where);

// Decodes accessor `index`, referenced from field `where` (e.g.
// "meshes[0].primitives[1].attributes.POSITION"). `type` is a TINYGLTF_TYPE_*
// or kAnyOutputType. Throws on a bad reference, type, component type, byte
// range (64-bit, overflow-safe, byteStride honoured), sparse index (must be
// in range and strictly increasing), over kMaxAccessorValues values (or
// kMaxTotalAccessorValues with those decoded before, counted in ctx), or a
// non-finite float. A missing bufferView reads as zeros (then sparse applies).
AccessorValues readAccessor(const LoadContext& ctx, int index, const std::string& where, int type,
                            ComponentRule rule);

}  // namespace locshade::scene::detail
