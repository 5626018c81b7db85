#include "io/glb.h"

#include <array>
#include <cstring>
#include <limits>

#include "error.h"

namespace locshade::io {
namespace {

void appendU32(std::string& out, std::uint32_t value) {
  std::array<char, 4> bytes{};
  std::memcpy(bytes.data(), &value, sizeof value);  // glTF is little-endian, as the host
  out.append(bytes.data(), bytes.size());
}

}  // namespace

std::size_t BinBuilder::append(std::span<const unsigned char> data) {
  const std::size_t at = bytes.size();
  bytes.insert(bytes.end(), data.begin(), data.end());
  bytes.resize((bytes.size() + 3) & ~std::size_t{3}, 0);
  return at;
}

std::span<const unsigned char> asBytes(std::span<const float> values) {
  return {reinterpret_cast<const unsigned char*>(values.data()), values.size_bytes()};
}

std::size_t addBufferView(nlohmann::json& gltf, BinBuilder& bin,
                          std::span<const unsigned char> data, std::optional<int> target) {
  nlohmann::json view = {
      {"buffer", 0}, {"byteOffset", bin.append(data)}, {"byteLength", data.size()}};
  if (target) view["target"] = *target;
  nlohmann::json& views = gltf["bufferViews"];
  views.push_back(std::move(view));
  return views.size() - 1;
}

std::string glbBytes(const nlohmann::json& gltf, std::span<const unsigned char> bin, bool withBin,
                     std::string_view what) {
  std::string text = gltf.dump();
  text.resize((text.size() + 3) & ~std::size_t{3}, ' ');
  const std::uint64_t total = 12 + 8 + text.size() + (withBin ? 8 + bin.size() : 0);
  if (total > std::numeric_limits<std::uint32_t>::max()) {
    throw Error(
        std::string(what) + ": " + std::to_string(total) + " bytes is over the GLB limit of 4 GiB",
        Error::Kind::Runtime);
  }
  std::string out;
  out.reserve(static_cast<std::size_t>(total));
  out.append("glTF");
  appendU32(out, 2);
  appendU32(out, static_cast<std::uint32_t>(total));
  appendU32(out, static_cast<std::uint32_t>(text.size()));
  out.append("JSON");
  out.append(text);
  if (withBin) {
    appendU32(out, static_cast<std::uint32_t>(bin.size()));
    out.append("BIN");
    out.push_back('\0');
    out.append(reinterpret_cast<const char*>(bin.data()), bin.size());
  }
  return out;
}

}  // namespace locshade::io
