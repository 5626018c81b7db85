#pragma once
// What an export says its offset attributes are (docs/export-metadata.md,
// "What the file carries"): per edited primitive the number of
// _LOCSHADE_OFFSET_<n> attributes and a checksum of their values, so that a
// reader finds attributes another tool stripped or changed. The checksum
// survives what Blender's exporter does to a mesh (vertices reordered, and
// split where UVs or normals part), so a round trip with Include ->
// Attributes still matches: it hashes each attribute's distinct values,
// not their order or repetition.
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace locshade::replay {

// FNV-1a (32-bit) over, for each attribute n in ascending order: n and the
// number of its distinct values (uint32, little-endian), then its distinct
// float32 bit patterns in ascending order (uint32, little-endian each);
// "fnv1a32:" and 8 lower-case hex digits. `attributes` maps n to the values.
// The web player's twin is web/common/metadata.js, offsetChecksum.
std::string offsetChecksum(const std::map<std::size_t, std::vector<float>>& attributes);

// Blender's glTF exporter drops custom vertex attributes unless told to keep
// them: the sentence every "missing attribute" message ends with.
inline constexpr const char* kKeepAttributesHint =
    "Blender's glTF exporter keeps them only with Include -> Attributes checked "
    "(export_attributes=True)";

}  // namespace locshade::replay
