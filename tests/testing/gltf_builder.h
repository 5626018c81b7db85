#pragma once
// Small glTF documents built in memory for the loader's tests: one buffer
// (a data: URI, an external URI or the GLB BIN chunk) with bufferViews and
// accessors appended as needed, the GLB container around any JSON text, and
// the one-triangle scenes most cases start from.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "testing/base64.h"

namespace locshade::testing {

// glTF accessor component types.
inline constexpr int kFloat = 5126;
inline constexpr int kUShort = 5123;
inline constexpr int kUByte = 5121;
inline constexpr int kUInt = 5125;

class GltfBuilder {
 public:
  GltfBuilder() {
    doc_ = {{"asset", {{"version", "2.0"}}},
            {"bufferViews", nlohmann::json::array()},
            {"accessors", nlohmann::json::array()}};
  }

  // The document without its "buffers" (gltf() and glb() add them).
  nlohmann::json& doc() { return doc_; }
  const nlohmann::json& doc() const { return doc_; }
  // The buffer's bytes so far.
  const std::vector<unsigned char>& bytes() const { return bytes_; }

  // Appends `size` raw bytes (4-byte aligned) as a new bufferView; returns its index.
  int addView(const void* data, std::size_t size) {
    while (bytes_.size() % 4 != 0) bytes_.push_back(0);
    const std::size_t offset = bytes_.size();
    const auto* p = static_cast<const unsigned char*>(data);
    bytes_.insert(bytes_.end(), p, p + size);
    doc_["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}});
    return static_cast<int>(doc_["bufferViews"].size()) - 1;
  }

  // Appends `values` as a bufferView of their own and an accessor of `count`
  // elements over it (count need not match: tests give wrong ones on purpose);
  // returns the accessor's index.
  template <typename T>
  int addAccessor(const std::vector<T>& values, int componentType, const char* type,
                  std::size_t count) {
    const int view = addView(values.data(), values.size() * sizeof(T));
    doc_["accessors"].push_back(
        {{"bufferView", view}, {"componentType", componentType}, {"count", count}, {"type", type}});
    return static_cast<int>(doc_["accessors"].size()) - 1;
  }

  // Adds an animation of node 0's translation: `times` as the input accessor,
  // `values` (VEC3, values.size() / 3 elements) as the output accessor, and
  // `interpolation` when given (glTF's default, LINEAR, when null).
  void addTranslationAnimation(const std::vector<float>& times, const std::vector<float>& values,
                               const char* interpolation = nullptr) {
    const int input = addAccessor(times, kFloat, "SCALAR", times.size());
    const int output = addAccessor(values, kFloat, "VEC3", values.size() / 3);
    nlohmann::json sampler = {{"input", input}, {"output", output}};
    if (interpolation) sampler["interpolation"] = interpolation;
    doc_["animations"] = {
        {{"samplers", {sampler}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}}}}};
  }

  // The document with its buffer as a data: URI, or as `uri` when given.
  nlohmann::json gltf(const std::string& uri = "") const {
    nlohmann::json out = doc_;
    out["buffers"] = {
        {{"byteLength", bytes_.size()},
         {"uri", uri.empty() ? "data:application/octet-stream;base64," + base64(bytes_) : uri}}};
    return out;
  }

  // The document as a GLB whose buffer 0 is the BIN chunk.
  std::vector<unsigned char> glb() const;

 private:
  nlohmann::json doc_;
  std::vector<unsigned char> bytes_;
};

// A GLB of `text` (padded with spaces to 4 bytes when `pad`) and, unless
// empty, a BIN chunk of `bin` (zero-padded to 4 bytes); lengths as the spec says.
inline std::vector<unsigned char> glbFile(std::string text, std::vector<unsigned char> bin,
                                          bool pad = true) {
  while (pad && text.size() % 4 != 0) text += ' ';
  while (bin.size() % 4 != 0) bin.push_back(0);
  std::vector<unsigned char> file;
  auto put = [&](std::uint32_t v) {
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    file.insert(file.end(), p, p + 4);
  };
  file.insert(file.end(), {'g', 'l', 'T', 'F'});
  put(2);
  put(static_cast<std::uint32_t>(12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size())));
  put(static_cast<std::uint32_t>(text.size()));
  put(0x4E4F534A);  // "JSON"
  file.insert(file.end(), text.begin(), text.end());
  if (!bin.empty()) {
    put(static_cast<std::uint32_t>(bin.size()));
    put(0x004E4942);  // "BIN\0"
    file.insert(file.end(), bin.begin(), bin.end());
  }
  return file;
}

inline std::vector<unsigned char> GltfBuilder::glb() const {
  nlohmann::json out = doc_;
  out["buffers"] = {{{"byteLength", bytes_.size()}}};
  return glbFile(out.dump(), bytes_);
}

inline const std::vector<float> kTriangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

// A POSITION accessor without a bufferView (zeros, by the spec) of `count`
// vertices, non-indexed, with a sparse part: a few hundred bytes of JSON
// that declare as much as the caller likes.
inline nlohmann::json zeroPositions(std::uint64_t count) {
  GltfBuilder b;
  const int indices = b.addView(std::vector<std::uint32_t>{0, 7}.data(), 8);
  const std::vector<float> values = {1, 0, 0, 0, 1, 0};
  const int sparse = b.addView(values.data(), values.size() * sizeof(float));
  b.doc()["accessors"] = {{{"componentType", kFloat},
                           {"count", count},
                           {"type", "VEC3"},
                           {"sparse",
                            {{"count", 2},
                             {"indices", {{"bufferView", indices}, {"componentType", kUInt}}},
                             {"values", {{"bufferView", sparse}}}}}}};
  b.doc()["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}};
  b.doc()["nodes"] = {{{"mesh", 0}}};
  b.doc()["scenes"] = {{{"nodes", {0}}}};
  return b.gltf();
}

// One triangle: POSITION accessor 0, u16 indices accessor 1, in node 0 of scene 0.
inline GltfBuilder triangleBuilder(const std::vector<float>& positions = kTriangle,
                                   const std::vector<std::uint16_t>& indices = {0, 1, 2}) {
  GltfBuilder b;
  b.addAccessor(positions, kFloat, "VEC3", positions.size() / 3);
  b.addAccessor(indices, kUShort, "SCALAR", indices.size());
  b.doc()["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}};
  b.doc()["nodes"] = {{{"mesh", 0}}};
  b.doc()["scenes"] = {{{"nodes", {0}}}};
  b.doc()["scene"] = 0;
  return b;
}

// The triangle skinned: JOINTS_0 accessor 2 (u8), WEIGHTS_0 accessor 3, a skin
// of nodes 1 and 2 (node 2 the child of node 1).
inline GltfBuilder skinnedBuilder(const std::vector<std::uint8_t>& joints,
                                  const std::vector<float>& weights) {
  GltfBuilder b = triangleBuilder();
  b.addAccessor(joints, kUByte, "VEC4", 3);
  b.addAccessor(weights, kFloat, "VEC4", 3);
  auto& attributes = b.doc()["meshes"][0]["primitives"][0]["attributes"];
  attributes["JOINTS_0"] = 2;
  attributes["WEIGHTS_0"] = 3;
  b.doc()["nodes"] = {{{"mesh", 0}, {"skin", 0}}, {{"children", {2}}}, nlohmann::json::object()};
  b.doc()["scenes"][0]["nodes"] = {0, 1};
  b.doc()["skins"] = {{{"joints", {1, 2}}}};
  return b;
}

// A 2x1 24-bit BMP: texel 0 sRGB red, texel 1 blue at sRGB 188 (linear ~0.5029).
inline std::vector<unsigned char> tinyBmp() {
  std::vector<unsigned char> bmp(62, 0);
  auto put32 = [&](std::size_t at, std::uint32_t v) { std::memcpy(&bmp[at], &v, 4); };
  bmp[0] = 'B';
  bmp[1] = 'M';
  put32(2, 62);
  put32(10, 54);
  put32(14, 40);
  put32(18, 2);
  put32(22, 1);
  bmp[26] = 1;
  bmp[28] = 24;
  put32(34, 8);
  const unsigned char row[8] = {0, 0, 255, 188, 0, 0, 0, 0};  // BGR BGR pad
  std::memcpy(&bmp[54], row, 8);
  return bmp;
}

// `text` or `bytes` written to `path` as they are; returns `path`.
inline std::filesystem::path writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}
inline std::filesystem::path writeBytes(const std::filesystem::path& path,
                                        std::span<const unsigned char> bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  return path;
}

// `doc` written as `dir`/`name`; returns the path.
inline std::filesystem::path writeGltf(const std::filesystem::path& dir, const nlohmann::json& doc,
                                       const std::string& name = "model.gltf") {
  return writeText(dir / name, doc.dump());
}

}  // namespace locshade::testing
