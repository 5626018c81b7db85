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
// malformed to find it (glbLayoutProblem then reports the header).
std::span<const unsigned char> glbJsonChunk(std::span<const unsigned char> glb);

// What is wrong with the container of a GLB file (`glb` starts with "glTF"),
// or nullopt: version not 2, the header's length not the file size, chunk 0
// not a non-empty JSON chunk, chunk 0 or 1 cut off or overrunning the file,
// a BIN chunk length not a multiple of 4. tinygltf 2.7.0 reads no version,
// accepts a wrong length, and its BIN check forgets the 8-byte chunk header,
// so a BIN chunk overrunning the file by up to 8 bytes would be read past the
// end of `glb` (tests/scene_hostile_test.cpp, GlbCutInsideTheBinChunk...).
// A JSON chunk whose length is not a multiple of 4 is tolerated (as tinygltf
// does); the BIN chunk's type is left to tinygltf.
std::optional<std::string> glbLayoutProblem(std::span<const unsigned char> glb);

}  // namespace locshade::scene::detail
