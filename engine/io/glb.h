#pragma once
// Writing glTF binary containers (glTF 2.0 section 4.4, "GLB File Format
// Specification"): a BIN chunk assembled piece by piece, and the container
// around a JSON document and that chunk. Every export (edited scene, MToon
// bake) writes its .glb through here.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace locshade::io {

// The BIN chunk being built; every appended range starts 4-byte aligned (the
// alignment glTF requires of accessor data of every component type).
struct BinBuilder {
  std::vector<unsigned char> bytes;

  // Appends `data` and zero-pads to a multiple of 4; returns its offset.
  std::size_t append(std::span<const unsigned char> data);
};

// The bytes of a span of floats, for BinBuilder::append.
std::span<const unsigned char> asBytes(std::span<const float> values);

// Appends `data` to `bin` and a bufferView over it (buffer 0) to
// gltf["bufferViews"]; `target` is bufferView.target (34962 for vertex
// attributes), none for images. Returns the view's index.
std::size_t addBufferView(nlohmann::json& gltf, BinBuilder& bin,
                          std::span<const unsigned char> data, std::optional<int> target);

// The GLB container: 12-byte header, the JSON chunk (space padded), and the
// BIN chunk (zero padded) when withBin. Throws locshade::Error
// (Kind::Runtime) naming `what` (the output, for messages) when the total is
// over the format's 4 GiB limit.
std::string glbBytes(const nlohmann::json& gltf, std::span<const unsigned char> bin, bool withBin,
                     std::string_view what);

}  // namespace locshade::io
