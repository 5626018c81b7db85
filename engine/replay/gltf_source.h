#pragma once
// Internal to the edited-scene export and import: a glTF file read again, as
// the loader read it (same containment gate, same caps), plus its JSON as
// written, so the export can keep every field locshade itself ignores.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include "scene/scene.h"

namespace locshade::replay::detail {

struct GltfSource {
  std::string name;                   // the path as given, for messages
  tinygltf::Model model;              // buffers and URI images read through the loader's gate
  nlohmann::json json;                // the JSON text as written (a .glb: its JSON chunk)
  std::vector<std::string> refusals;  // the gate's refused URIs, for messages
};

// Reads and parses `file` (.gltf or .glb). Throws locshade::Error
// (Kind::Runtime when the file cannot be read, else InvalidInput).
GltfSource readGltfSource(const std::filesystem::path& file);

// Index in the file's meshes[mesh].primitives of the Scene's primitive
// `kept` (scene::load keeps only triangle primitives, so the two differ when
// a mesh also has points, lines, strips or fans). Preconditions: `mesh` and
// `kept` index a Scene loaded from this file.
std::size_t gltfPrimitiveIndex(const tinygltf::Model& model, int mesh, int kept);

// Throws locshade::Error unless the file's meshes are those of `scene`
// (same triangle primitives, same vertex counts): the file must not have
// changed since the scene was loaded from it.
void requireSameMeshes(const GltfSource& source, const scene::Scene& scene);

// The name of the offset attribute `n` (keyframe * columns + column):
// "_LOCSHADE_OFFSET_<n>".
inline constexpr const char* kOffsetPrefix = "_LOCSHADE_OFFSET_";
// Per edited primitive with expression deltas: extras.locshade_deltas, the
// offset key of each delta, [{"target": morph target, "key": key index}].
inline constexpr const char* kDeltasExtra = "locshade_deltas";
// Per edited mesh: extras.locshade_primitives, what each edited primitive
// carries, [{"primitive", "attributes", "checksum", "deltas"}] (deltas as
// kDeltasExtra's), where tools that drop primitive extras keep it.
inline constexpr const char* kPrimitivesExtra = "locshade_primitives";
std::string offsetAttribute(std::size_t n);

}  // namespace locshade::replay::detail
