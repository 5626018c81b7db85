#pragma once
// Internal to scene::load: a byte scan of the JSON text before tinygltf sees
// it. tinygltf converts nested extras recursively (deep nesting overflows the
// stack) and decodes data: URIs of any size, so both are bounded here.
#include <optional>
#include <span>
#include <string>
#include <vector>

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
// not a non-empty JSON chunk, a chunk cut off or overrunning the file, a
// later chunk not 4-byte aligned, a second JSON chunk or a BIN chunk
// anywhere but chunk 1 (the spec allows one of each). tinygltf 2.7.0 reads
// no version, accepts a wrong length, and its BIN check forgets the 8-byte
// chunk header, so a BIN chunk overrunning the file by up to 8 bytes would be
// read past the end of `glb` (tests/scene_hostile_test.cpp,
// GlbCutInsideTheBinChunk...). A JSON chunk whose length is not a multiple of
// 4 is tolerated (as tinygltf does).
std::optional<std::string> glbLayoutProblem(std::span<const unsigned char> glb);

// Chunks of an unknown type are to be ignored (the spec: extensions may add
// them); tinygltf refuses one in place of BIN. The GLB without them when it
// has any (a copy: the JSON and BIN chunks and a header with the new length),
// else nullopt. `glb` passed glbLayoutProblem.
std::optional<std::vector<unsigned char>> glbKnownChunks(std::span<const unsigned char> glb);

// The index of a bufferView whose JSON says "byteStride": 0, or nullopt: the
// spec requires 4 .. 252, and tinygltf reads an explicit 0 as "absent", so
// it is found in the text (a structural walk that skips strings).
std::optional<std::size_t> zeroByteStride(std::span<const unsigned char> json);

}  // namespace locshade::scene::detail
