#include "replay/export_mtoon.h"

#include <algorithm>
#include <optional>
#include <string>

namespace locshade::replay {
namespace {

using nlohmann::json;

constexpr const char* kExtension = "VRMC_materials_mtoon";
constexpr int kLinear = 9729;        // sampler filter LINEAR
constexpr int kClampToEdge = 33071;  // sampler wrap CLAMP_TO_EDGE

const char* encodingName(bake::TextureEncoding e) {
  return e == bake::TextureEncoding::Srgb ? "srgb" : "linear";
}

// The material JSON for `index`, or a new one that every primitive without a
// material now names (index -1: glTF's default material, which has nowhere
// to carry an extension).
json& materialFor(json& gltf, int index) {
  json& materials = gltf["materials"];
  if (!materials.is_array()) materials = json::array();
  if (index >= 0) return materials[static_cast<std::size_t>(index)];
  materials.push_back({{"name", "locshade default material"}});
  const std::size_t made = materials.size() - 1;
  if (gltf.contains("meshes"))
    for (json& mesh : gltf["meshes"])
      for (json& prim : mesh["primitives"])
        if (!prim.contains("material")) prim["material"] = made;
  return materials[made];
}

// One sampler for every shading-shift texture: bilinear without mipmaps
// (a mip level would average offsets across UV islands), clamped.
std::size_t addSampler(json& gltf) {
  json& samplers = gltf["samplers"];
  if (!samplers.is_array()) samplers = json::array();
  samplers.push_back({{"magFilter", kLinear},
                      {"minFilter", kLinear},
                      {"wrapS", kClampToEdge},
                      {"wrapT", kClampToEdge},
                      {"name", "locshade shading shift"}});
  return samplers.size() - 1;
}

std::size_t addTexture(json& gltf, io::BinBuilder& bin, const bake::MToonBake& bake,
                       const bake::MaterialShift& m, std::size_t sampler) {
  const std::string name = "locshade shading shift, material " + std::to_string(m.material) +
                           ", frame " + std::to_string(bake.frame);
  json& images = gltf["images"];
  if (!images.is_array()) images = json::array();
  images.push_back({{"bufferView", io::addBufferView(gltf, bin, m.png, std::nullopt)},
                    {"mimeType", "image/png"},
                    {"name", name}});
  json& textures = gltf["textures"];
  if (!textures.is_array()) textures = json::array();
  textures.push_back({{"sampler", sampler}, {"source", images.size() - 1}, {"name", name}});
  return textures.size() - 1;
}

}  // namespace

void addMToonMaterials(json& gltf, io::BinBuilder& bin, const bake::MToonBake& bake) {
  std::optional<std::size_t> sampler;
  for (const bake::MaterialShift& m : bake.materials) {
    json& material = materialFor(gltf, m.material);
    json& extensions = material["extensions"];
    if (!extensions.is_object()) extensions = json::object();
    json& ext = extensions[kExtension];
    if (!ext.is_object()) ext = json::object();
    ext["specVersion"] = "1.0";
    // Shade = base colour x the shot's shade level, as locshade shades; the
    // base colour texture multiplies the shade colour too (both sRGB).
    json base = {1.0, 1.0, 1.0, 1.0};
    if (material.contains("pbrMetallicRoughness")) {
      const json& pbr = material["pbrMetallicRoughness"];
      if (pbr.contains("baseColorFactor") && pbr["baseColorFactor"].is_array() &&
          pbr["baseColorFactor"].size() == 4)
        base = pbr["baseColorFactor"];
      if (pbr.contains("baseColorTexture")) ext["shadeMultiplyTexture"] = pbr["baseColorTexture"];
    }
    ext["shadeColorFactor"] = {base[0].get<double>() * m.shadeLevel,
                               base[1].get<double>() * m.shadeLevel,
                               base[2].get<double>() * m.shadeLevel};
    ext["shadingShiftFactor"] = m.shift;
    ext["shadingToonyFactor"] = m.toony;
    if (m.textured) {
      if (!sampler) sampler = addSampler(gltf);
      ext["shadingShiftTexture"] = {
          {"index", addTexture(gltf, bin, bake, m, *sampler)}, {"texCoord", 0}, {"scale", m.scale}};
    } else {
      ext.erase("shadingShiftTexture");
    }
  }
  json& used = gltf["extensionsUsed"];
  if (!used.is_array()) used = json::array();
  if (std::find(used.begin(), used.end(), kExtension) == used.end()) used.push_back(kExtension);
}

json mtoonJson(const bake::MToonBake& bake) {
  json materials = json::array();
  for (const bake::MaterialShift& m : bake.materials) {
    json entry = {{"material", m.material < 0 ? json(nullptr) : json(m.material)},
                  {"textured", m.textured},
                  {"shading_shift_factor", m.shift},
                  {"shading_toony_factor", m.toony},
                  {"shade_level", m.shadeLevel}};
    if (m.textured) {
      entry["texture_scale"] = m.scale;
      entry["offset_range"] = {m.lo, m.hi};
      entry["covered_texels"] = m.covered;
      entry["step"] = m.step;
      entry["max_quantisation_error"] = m.maxQuantisationError;
    }
    materials.push_back(std::move(entry));
  }
  return {{"frame", bake.frame}, {"size", bake.size},    {"encoding", encodingName(bake.encoding)},
          {"light", 0},          {"channel", "diffuse"}, {"materials", std::move(materials)},
          {"notes", bake.notes}};
}

json mtoonReportJson(const bake::MToonBake& bake) {
  json out = mtoonJson(bake);
  out["ms"] = bake.ms;
  return out;
}

}  // namespace locshade::replay
