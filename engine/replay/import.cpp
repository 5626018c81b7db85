#include "replay/import.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "edit/light_keys.h"
#include "error.h"
#include "replay/gltf_source.h"
#include "scene/load_accessor.h"
#include "scene/load_context.h"

namespace locshade::replay {
namespace {

using nlohmann::json;
namespace sd = scene::detail;

// The light keys' blend exponent the offsets were painted under. The engine
// blends with one exponent (edit::kLightKeyPower), so a file that states
// another would not play here as it did where it was made. Exports written
// before the field existed state none: version 1 always blended with 4.
void checkLightKeyPower(const json& extras, const std::string& where) {
  const auto power = extras.find("light_key_power");
  std::ostringstream expected;
  expected << edit::kLightKeyPower;
  if (power == extras.end()) return;
  if (!power->is_number() || power->get<double>() != edit::kLightKeyPower)
    throw Error(where + ".light_key_power: must be " + expected.str() +
                " (the exponent this engine blends light keys with), got " + power->dump());
}

// The header fields of extras.locshade (types checked by nlohmann's get).
ImportedOffsets readHeader(const json& extras, const std::string& where) {
  if (extras.value("version", 0) != 1) {
    throw Error(where + ".version: only version 1 is supported");
  }
  ImportedOffsets out;
  out.fps = extras.at("fps").get<double>();
  const json& animation = extras.at("animation");
  out.animation = animation.is_null() ? -1 : animation.get<int>();
  for (const json& key : extras.at("keyframes"))
    out.keyframes.push_back(key.at("frame").get<int>());
  if (!std::is_sorted(out.keyframes.begin(), out.keyframes.end()) ||
      std::adjacent_find(out.keyframes.begin(), out.keyframes.end()) != out.keyframes.end()) {
    throw Error(where + ".keyframes: frames must be strictly increasing");
  }
  for (const json& column : extras.at("columns")) {
    const std::string channel = column.at("channel").get<std::string>();
    if (channel != "diffuse" && channel != "specular") {
      throw Error(where + ".columns: channel '" + channel + "' is not diffuse or specular");
    }
    out.columns.push_back({column.at("light").get<int>(), channel == "specular"
                                                              ? edit::Channel::Specular
                                                              : edit::Channel::Diffuse});
  }
  if (const auto keys = extras.find("light_keys"); keys != extras.end()) {
    for (std::size_t k = 0; k < keys->size(); ++k) {
      const json& key = keys->at(k);
      const std::string at = where + ".light_keys[" + std::to_string(k) + "]";
      const json& d = key.at("direction");
      const glm::dvec3 direction{d.at(0).get<double>(), d.at(1).get<double>(),
                                 d.at(2).get<double>()};
      if (!std::isfinite(direction.x) || !std::isfinite(direction.y) ||
          !std::isfinite(direction.z) || direction == glm::dvec3(0.0))
        throw Error(at + ".direction: must be a finite non-zero vector");
      if (key.at("key").get<std::size_t>() != out.keyframes.size() + k)
        throw Error(at + ".key: must be " + std::to_string(out.keyframes.size() + k) +
                    " (the keyframes come first)");
      out.lightKeys.push_back(session::KeyRef::lightKey(key.at("light").get<int>(), direction,
                                                        key.at("frame").get<int>()));
    }
    if (!keys->empty()) checkLightKeyPower(extras, where);
  }
  return out;
}

// A primitive's extras.locshade_deltas: the morph target of each delta key
// (which follow the keyframes and light keys, in order).
std::vector<int> readDeltaTargets(const tinygltf::Primitive& prim, const std::string& where,
                                  std::size_t firstKey) {
  if (!prim.extras.IsObject() || !prim.extras.Has(detail::kDeltasExtra)) return {};
  const tinygltf::Value& deltas = prim.extras.Get(detail::kDeltasExtra);
  const std::string at = where + ".extras." + detail::kDeltasExtra;
  if (!deltas.IsArray()) throw Error(at + ": must be an array");
  std::vector<int> targets;
  for (std::size_t m = 0; m < deltas.ArrayLen(); ++m) {
    const tinygltf::Value& d = deltas.Get(static_cast<int>(m));
    const std::string item = at + "[" + std::to_string(m) + "]";
    if (!d.IsObject() || !d.Get("target").IsInt() || !d.Get("key").IsInt() ||
        d.Get("target").GetNumberAsInt() < 0)
      throw Error(item + ": must be {\"target\": index, \"key\": index}");
    if (static_cast<std::size_t>(d.Get("key").GetNumberAsInt()) != firstKey + m)
      throw Error(item + ".key: must be " + std::to_string(firstKey + m) +
                  " (after the keyframes and light keys, in order)");
    targets.push_back(d.Get("target").GetNumberAsInt());
  }
  return targets;
}

// The offsets of one primitive, or empty when it has no offset attribute.
std::vector<std::vector<float>> readPrimitive(const sd::LoadContext& ctx,
                                              const tinygltf::Primitive& prim,
                                              const std::string& where, std::size_t vertices,
                                              std::size_t keyframes, std::size_t columns) {
  const auto& attributes = prim.attributes;
  const bool any = std::any_of(attributes.begin(), attributes.end(), [](const auto& a) {
    return a.first.starts_with(detail::kOffsetPrefix);
  });
  if (!any) return {};
  std::vector<std::vector<float>> out(keyframes, std::vector<float>(vertices * columns));
  for (std::size_t k = 0; k < keyframes; ++k) {
    for (std::size_t c = 0; c < columns; ++c) {
      const std::string name = detail::offsetAttribute(k * columns + c);
      const auto it = attributes.find(name);
      if (it == attributes.end()) ctx.fail(where, name + " is missing");
      const auto values = sd::readAccessor(ctx, it->second, where + "." + name,
                                           TINYGLTF_TYPE_SCALAR, sd::ComponentRule::Float);
      if (values.count != vertices) {
        ctx.fail(where + "." + name, std::to_string(values.count) + " values for " +
                                         std::to_string(vertices) + " vertices");
      }
      for (std::size_t v = 0; v < vertices; ++v) {
        out[k][v * columns + c] = static_cast<float>(values.values[v]);  // exact: read as float
      }
    }
  }
  return out;
}

// owner.extras.locshade, or null.
const json* locshadeOf(const json& owner) {
  const auto extras = owner.find("extras");
  if (extras == owner.end() || !extras->is_object()) return nullptr;
  const auto found = extras->find("locshade");
  return found == extras->end() ? nullptr : &*found;
}

// The root's extras.locshade, else the default scene's (a tool that keeps
// only scene extras still hands back a readable file); `where` names it.
const json* findMetadata(const json& gltf, std::string& where) {
  if (const json* root = locshadeOf(gltf)) {
    where = "extras.locshade";
    return root;
  }
  const auto scenes = gltf.find("scenes");
  if (scenes == gltf.end() || !scenes->is_array() || scenes->empty()) return nullptr;
  const auto chosen = gltf.find("scene");
  const std::size_t index =
      chosen != gltf.end() && chosen->is_number_unsigned() ? chosen->get<std::size_t>() : 0;
  if (index >= scenes->size() || !(*scenes)[index].is_object()) return nullptr;
  where = "scenes[" + std::to_string(index) + "].extras.locshade";
  return locshadeOf((*scenes)[index]);
}

}  // namespace

std::optional<ImportedOffsets> readEditedOffsets(const scene::Scene& scene) {
  const detail::GltfSource src = detail::readGltfSource(scene.source);
  detail::requireSameMeshes(src, scene);
  std::string field;
  const json* metadata = findMetadata(src.json, field);
  if (!metadata) return std::nullopt;
  ImportedOffsets out;
  try {
    out = readHeader(*metadata, src.name + ": " + field);
  } catch (const json::exception& e) {
    throw Error(src.name + ": " + field + ": " + e.what());
  }
  const sd::LoadContext ctx{src.model, src.name, src.refusals};
  for (const scene::Instance& inst : scene.instances) {
    const std::size_t p = detail::gltfPrimitiveIndex(src.model, inst.mesh, inst.primitive);
    const std::string where = "meshes[" + std::to_string(inst.mesh) + "].primitives[" +
                              std::to_string(p) + "].attributes";
    const tinygltf::Primitive& prim =
        src.model.meshes[static_cast<std::size_t>(inst.mesh)].primitives[p];
    const std::size_t firstDelta = out.keyframes.size() + out.lightKeys.size();
    std::vector<int> targets = readDeltaTargets(
        prim, "meshes[" + std::to_string(inst.mesh) + "].primitives[" + std::to_string(p) + "]",
        firstDelta);
    out.offsets.push_back(readPrimitive(ctx, prim, where, scene.primitive(inst).vertexCount(),
                                        firstDelta + targets.size(), out.columns.size()));
    out.deltaTargets.push_back(std::move(targets));
  }
  return out;
}

}  // namespace locshade::replay
