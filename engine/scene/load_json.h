#pragma once
// Internal to scene::load: a byte scan of the JSON text before tinygltf sees
// it. tinygltf converts nested extras recursively (deep nesting overflows the
// stack) and decodes data: URIs of any size, so both are bounded here.
#include <optional>
#include <span>
#include <string>

namespace locshade::scene::detail {

// What is wrong with the shape of `json` (nesting deeper than kMaxJsonDepth,
// a string longer than kMaxJsonStringBytes), or nullopt. It does not
// validate the JSON; tinygltf's parser does.
std::optional<std::string> jsonShapeProblem(std::span<const unsigned char> json);

// The JSON chunk of a GLB file, or an empty span when the header is too
// malformed to find it (tinygltf then reports the header).
std::span<const unsigned char> glbJsonChunk(std::span<const unsigned char> glb);

}  // namespace locshade::scene::detail
