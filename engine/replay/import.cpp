#include "replay/import.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <string>

#include "edit/light_keys.h"
#include "error.h"
#include "replay/gltf_source.h"
#include "replay/offset_checksum.h"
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

// The delta table [{"target", "key"}] at `at`: the morph target of each
// delta key (which follow the keyframes and light keys, in order).
std::vector<int> readDeltaTable(const json& deltas, const std::string& at, std::size_t firstKey) {
  if (!deltas.is_array()) throw Error(at + ": must be an array");
  std::vector<int> targets;
  for (std::size_t m = 0; m < deltas.size(); ++m) {
    const json& d = deltas[m];
    const std::string item = at + "[" + std::to_string(m) + "]";
    const auto target = d.is_object() ? d.find("target") : d.end();
    const auto key = d.is_object() ? d.find("key") : d.end();
    if (!d.is_object() || target == d.end() || key == d.end() || !target->is_number_integer() ||
        !key->is_number_integer() || target->get<long long>() < 0)
      throw Error(item + ": must be {\"target\": index, \"key\": index}");
    if (key->get<long long>() != static_cast<long long>(firstKey + m))
      throw Error(item + ".key: must be " + std::to_string(firstKey + m) +
                  " (after the keyframes and light keys, in order)");
    targets.push_back(target->get<int>());
  }
  return targets;
}

// meshes[mesh].extras.locshade_primitives's entry for primitive `p`, or null.
const json* listedPrimitive(const json& gltf, std::size_t mesh, std::size_t p) {
  const json* extras = nullptr;
  if (const auto meshes = gltf.find("meshes");
      meshes != gltf.end() && meshes->is_array() && mesh < meshes->size())
    if (const auto e = (*meshes)[mesh].find("extras"); e != (*meshes)[mesh].end() && e->is_object())
      extras = &*e;
  if (!extras) return nullptr;
  const auto listed = extras->find(detail::kPrimitivesExtra);
  if (listed == extras->end() || !listed->is_array()) return nullptr;
  for (const json& entry : *listed)
    if (entry.is_object() && entry.value("primitive", -1) == static_cast<long long>(p))
      return &entry;
  return nullptr;
}

// A primitive's delta table: its extras.locshade_deltas (where exports put it
// first), else its mesh's extras.locshade_primitives entry (where Blender
// keeps it); empty without either.
std::vector<int> readDeltaTargets(const json& gltf, const json* listed, std::size_t mesh,
                                  std::size_t p, std::size_t firstKey) {
  const std::string where =
      "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(p) + "]";
  const json& prim = gltf.at("meshes").at(mesh).at("primitives").at(p);
  if (const auto extras = prim.find("extras"); extras != prim.end() && extras->is_object())
    if (const auto deltas = extras->find(detail::kDeltasExtra); deltas != extras->end())
      return readDeltaTable(*deltas, where + ".extras." + detail::kDeltasExtra, firstKey);
  if (listed && listed->contains("deltas"))
    return readDeltaTable(listed->at("deltas"),
                          "meshes[" + std::to_string(mesh) + "].extras." +
                              detail::kPrimitivesExtra + " (primitive " + std::to_string(p) +
                              ").deltas",
                          firstKey);
  return {};
}

std::size_t offsetAttributeCount(const tinygltf::Primitive& prim) {
  return static_cast<std::size_t>(
      std::count_if(prim.attributes.begin(), prim.attributes.end(),
                    [](const auto& a) { return a.first.starts_with(detail::kOffsetPrefix); }));
}

// What the file says a primitive carries against what it has: a missing
// attribute is a stripped file, other values a changed one.
void checkListed(const json* listed, const std::vector<std::vector<float>>& offsets,
                 std::size_t columns, std::size_t found, const std::string& where,
                 const std::string& file) {
  if (!listed) return;
  const std::size_t expected = listed->value("attributes", std::size_t{0});
  if (found < expected)
    throw Error(file + ": " + where + ": " + std::to_string(found) + " of the " +
                std::to_string(expected) +
                " offset attributes its mesh's extras.locshade_primitives lists are in the "
                "file: a tool stripped them and the edit would play as unedited; " +
                kKeepAttributesHint);
  std::map<std::size_t, std::vector<float>> values;
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    const std::size_t vertices = columns ? offsets[k].size() / columns : 0;
    for (std::size_t c = 0; c < columns; ++c) {
      std::vector<float> column(vertices);
      for (std::size_t v = 0; v < vertices; ++v) column[v] = offsets[k][v * columns + c];
      values.emplace(k * columns + c, std::move(column));
    }
  }
  const std::string checksum = offsetChecksum(values);
  const std::string want = listed->value("checksum", std::string());
  if (!want.empty() && checksum != want)
    throw Error(file + ": " + where + ": its offset attributes hash to " + checksum +
                ", its mesh's extras.locshade_primitives lists " + want +
                ": their values were changed after locshade wrote them");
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

// The metadata's total against the file's: a tool that stripped every
// offset attribute and kept the scene's extras (Blender's default export)
// would otherwise play as the unedited scene.
void checkAttributeTotal(const json& metadata, const std::string& field, std::size_t found,
                         const std::string& file) {
  const auto listing = metadata.find("offset_attributes");
  if (listing == metadata.end() || !listing->is_object()) return;  // written before the field
  const std::size_t expected = listing->value("attributes", std::size_t{0});
  if (found < expected)
    throw Error(file + ": " + field + ".offset_attributes: the file should carry " +
                std::to_string(expected) + " _LOCSHADE_OFFSET_ attribute(s) and has " +
                std::to_string(found) +
                ": a tool stripped them and the edit would play as unedited; " +
                kKeepAttributesHint);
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
  std::size_t found = 0;
  for (const scene::Instance& inst : scene.instances) {
    const auto mesh = static_cast<std::size_t>(inst.mesh);
    const std::size_t p = detail::gltfPrimitiveIndex(src.model, inst.mesh, inst.primitive);
    const std::string primitive =
        "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(p) + "]";
    const tinygltf::Primitive& prim = src.model.meshes[mesh].primitives[p];
    const std::size_t firstDelta = out.keyframes.size() + out.lightKeys.size();
    const json* listed = listedPrimitive(src.json, mesh, p);
    std::vector<int> targets = readDeltaTargets(src.json, listed, mesh, p, firstDelta);
    const std::size_t attributes = offsetAttributeCount(prim);
    found += attributes;
    out.offsets.push_back(readPrimitive(ctx, prim, primitive + ".attributes",
                                        scene.primitive(inst).vertexCount(),
                                        firstDelta + targets.size(), out.columns.size()));
    checkListed(listed, out.offsets.back(), out.columns.size(), attributes, primitive, src.name);
    out.deltaTargets.push_back(std::move(targets));
  }
  checkAttributeTotal(*metadata, field, found, src.name);
  return out;
}

}  // namespace locshade::replay
