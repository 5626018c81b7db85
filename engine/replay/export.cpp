// The edited-scene export (docs/export-metadata.md): the input glTF as
// written, made self-contained in one .glb, plus one float vertex attribute
// per (keyframe, column) on every edited primitive and the shot's metadata
// (replay/export_metadata.h) in the root's and every scene's extras.locshade.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include "error.h"
#include "io/atomic_file.h"
#include "io/glb.h"
#include "replay/export_face_map.h"
#include "replay/export_metadata.h"
#include "replay/export_mtoon.h"
#include "replay/gltf_source.h"
#include "replay/offset_checksum.h"
#include "replay/report.h"

namespace locshade::replay {
namespace {

namespace fs = std::filesystem;
using detail::GltfSource;
using io::addBufferView;
using io::asBytes;
using io::BinBuilder;
using nlohmann::json;

constexpr int kArrayBuffer = 34962;  // bufferView.target of vertex attributes
constexpr int kFloat = 5126;         // accessor.componentType FLOAT

// Per key, the instance's offsets laid out [vertex][column]: the time
// keyframes, then the light keys, then the instance's expression deltas (of
// morph targets deltaTargets, in the store's order); no keys when the
// instance is unedited.
struct InstanceOffsets {
  std::vector<std::vector<float>> keys;
  std::vector<int> deltaTargets;
  bool empty() const { return keys.empty(); }
};

// Every buffer (GLB BIN chunk, data: URI, contained external file), as the
// loader read it, goes into the one new buffer; bufferViews are re-pointed.
void mergeBuffers(GltfSource& src, BinBuilder& bin) {
  std::vector<std::size_t> base;
  for (const auto& buffer : src.model.buffers) base.push_back(bin.append(buffer.data));
  if (!src.json.contains("bufferViews")) return;
  for (json& view : src.json["bufferViews"]) {
    const auto b = view.at("buffer").get<std::size_t>();
    if (b >= base.size())
      throw Error(src.name + ": bufferViews: buffer " + std::to_string(b) + " does not exist");
    view["buffer"] = 0;
    view["byteOffset"] = base[b] + view.value("byteOffset", std::size_t{0});
  }
}

bool startsWith(std::span<const unsigned char> bytes, std::size_t at, std::string_view magic) {
  return bytes.size() >= at + magic.size() &&
         std::memcmp(bytes.data() + at, magic.data(), magic.size()) == 0;
}

// The image's media type from its bytes, else as the file declared it.
std::string mimeTypeOf(std::span<const unsigned char> bytes, const std::string& declared) {
  if (startsWith(bytes, 0, "\x89PNG\r\n\x1a\n")) return "image/png";
  if (startsWith(bytes, 0, "\xff\xd8\xff")) return "image/jpeg";
  if (startsWith(bytes, 0, "RIFF") && startsWith(bytes, 8, "WEBP")) return "image/webp";
  if (startsWith(bytes, 0, "\xabKTX 20\xbb")) return "image/ktx2";
  return declared;
}

// External and data: URI images become bufferViews of the new buffer.
void embedImages(GltfSource& src, BinBuilder& bin) {
  if (!src.json.contains("images")) return;
  json& images = src.json["images"];
  for (std::size_t i = 0; i < images.size() && i < src.model.images.size(); ++i) {
    json& image = images[i];
    if (!image.contains("uri")) continue;
    const tinygltf::Image& read = src.model.images[i];
    const std::string where = src.name + ": images[" + std::to_string(i) + "]";
    if (read.image.empty()) {
      std::string why;
      for (const auto& refusal : src.refusals) why += "; " + refusal;
      throw Error(where + ".uri: could not be read" + why);
    }
    const std::string mime = mimeTypeOf(read.image, read.mimeType);
    if (mime.empty()) throw Error(where + ": unknown image format, cannot embed it in the .glb");
    image.erase("uri");
    image["bufferView"] = addBufferView(src.json, bin, read.image, std::nullopt);
    image["mimeType"] = mime;
  }
}

// A re-export replaces the offsets of an earlier export.
void stripOldOffsets(json& gltf) {
  if (!gltf.contains("meshes")) return;
  for (json& mesh : gltf["meshes"]) {
    if (!mesh.contains("primitives")) continue;
    for (json& prim : mesh["primitives"]) {
      if (!prim.contains("attributes") || !prim["attributes"].is_object()) continue;
      json& attributes = prim["attributes"];
      for (auto it = attributes.begin(); it != attributes.end();) {
        it = it.key().starts_with(detail::kOffsetPrefix) ? attributes.erase(it) : std::next(it);
      }
      if (prim.contains("extras") && prim["extras"].is_object())
        prim["extras"].erase(std::string(detail::kDeltasExtra));
    }
    if (mesh.contains("extras") && mesh["extras"].is_object())
      mesh["extras"].erase(std::string(detail::kPrimitivesExtra));
  }
}

std::vector<InstanceOffsets> gatherOffsets(const scene::Scene& scene,
                                           const session::OffsetStore& store) {
  const std::size_t columns = store.columns().size();
  std::vector<InstanceOffsets> all(scene.instances.size());
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    if (!store.edited(i)) continue;
    const std::size_t need = scene.primitive(scene.instances[i]).vertexCount() * columns;
    const auto add = [&](std::vector<float> offsets, const std::string& what) {
      if (offsets.size() < need) {
        throw Error("--export: instance " + std::to_string(i) + " " + what + " has " +
                        std::to_string(offsets.size()) + " offsets, expected " +
                        std::to_string(need),
                    Error::Kind::Runtime);
      }
      offsets.resize(need);
      all[i].keys.push_back(std::move(offsets));
    };
    for (std::size_t k = 0; k < store.keyframes().size(); ++k)
      add(store.keyframeOffsets(i, k), "keyframe " + std::to_string(k));
    for (std::size_t k = 0; k < store.lightKeys().size(); ++k)
      add(store.lightKeyOffsets(i, k), "light key " + std::to_string(k));
    for (std::size_t d = 0; d < store.deltas().size(); ++d) {
      if (store.deltas()[d].instance != i) continue;
      add(store.deltaOffsets(d), "expression delta " + std::to_string(d));
      all[i].deltaTargets.push_back(store.deltas()[d].target);
    }
  }
  return all;
}

// What a node draws: per kept (triangle) primitive of its mesh, its offsets
// or null when unedited.
using Variant = std::vector<const InstanceOffsets*>;

bool sameOffsets(const InstanceOffsets* a, const InstanceOffsets* b) {
  if (!a || !b) return a == b;
  if (a->keys.size() != b->keys.size() || a->deltaTargets != b->deltaTargets) return false;
  for (std::size_t k = 0; k < a->keys.size(); ++k) {
    const auto& x = a->keys[k];
    const auto& y = b->keys[k];
    if (x.size() != y.size() || std::memcmp(x.data(), y.data(), x.size() * sizeof(float)) != 0)
      return false;
  }
  return true;
}

bool sameVariant(const Variant& a, const Variant& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), sameOffsets);
}

// owner.extras as an object: created when absent; any other value (glTF
// allows one) is kept under "original".
json& objectExtras(json& owner) {
  if (owner.contains("extras") && !owner["extras"].is_object())
    owner["extras"] = json{{"original", owner["extras"]}};
  if (!owner.contains("extras")) owner["extras"] = json::object();
  return owner["extras"];
}

// One float SCALAR attribute per (key, column) on primitive `gp` of glTF
// mesh `mesh`; the keys of its expression deltas listed in its
// extras.locshade_deltas, and what it carries (attributes, checksum, deltas)
// in the mesh's extras.locshade_primitives, which survives tools that drop
// primitive extras (Blender keeps mesh extras, not primitive extras).
void addOffsetAttributes(json& gltf, BinBuilder& bin, json& mesh, std::size_t gp,
                         const InstanceOffsets& offsets, std::size_t columns) {
  json& prim = mesh["primitives"][gp];
  json deltas = json::array();
  const std::size_t first = offsets.keys.size() - offsets.deltaTargets.size();
  for (std::size_t m = 0; m < offsets.deltaTargets.size(); ++m)
    deltas.push_back({{"target", offsets.deltaTargets[m]}, {"key", first + m}});
  if (!offsets.deltaTargets.empty()) objectExtras(prim)[std::string(detail::kDeltasExtra)] = deltas;
  std::map<std::size_t, std::vector<float>> values;
  for (std::size_t k = 0; k < offsets.keys.size(); ++k) {
    const std::size_t vertices = offsets.keys[k].size() / columns;
    for (std::size_t c = 0; c < columns; ++c) {
      std::vector<float> column(vertices);
      for (std::size_t v = 0; v < vertices; ++v) column[v] = offsets.keys[k][v * columns + c];
      const auto [lo, hi] = std::minmax_element(column.begin(), column.end());
      const std::size_t n = k * columns + c;
      json accessor = {{"bufferView", addBufferView(gltf, bin, asBytes(column), kArrayBuffer)},
                       {"componentType", kFloat},
                       {"count", vertices},
                       {"type", "SCALAR"},
                       {"min", {*lo}},
                       {"max", {*hi}},
                       {"name", "locshade offset " + std::to_string(n)}};
      json& accessors = gltf["accessors"];
      accessors.push_back(std::move(accessor));
      prim["attributes"][detail::offsetAttribute(n)] = accessors.size() - 1;
      values.emplace(n, std::move(column));
    }
  }
  json entry = {
      {"primitive", gp}, {"attributes", values.size()}, {"checksum", offsetChecksum(values)}};
  if (!deltas.empty()) entry["deltas"] = std::move(deltas);
  json& listed = objectExtras(mesh)[std::string(detail::kPrimitivesExtra)];
  if (!listed.is_array()) listed = json::array();
  listed.push_back(std::move(entry));
}

// What the file carries, for the metadata: every mesh's listing, with the
// mesh's index and name (another tool may renumber meshes), and the total.
json offsetListing(const json& gltf) {
  json primitives = json::array();
  std::size_t total = 0;
  if (!gltf.contains("meshes")) return {{"attributes", 0}, {"primitives", primitives}};
  const json& meshes = gltf["meshes"];
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const json& mesh = meshes[m];
    if (!mesh.contains("extras") || !mesh["extras"].is_object() ||
        !mesh["extras"].contains(detail::kPrimitivesExtra))
      continue;
    for (const json& entry : mesh["extras"][detail::kPrimitivesExtra]) {
      json item = {{"mesh", m},
                   {"mesh_name", mesh.contains("name") ? mesh["name"] : json(nullptr)},
                   {"primitive", entry["primitive"]},
                   {"attributes", entry["attributes"]},
                   {"checksum", entry["checksum"]}};
      total += entry["attributes"].get<std::size_t>();
      primitives.push_back(std::move(item));
    }
  }
  return {{"attributes", total}, {"primitives", std::move(primitives)}};
}

// Per node, what it draws (all null for a node without edits).
std::vector<Variant> nodeVariants(const scene::Scene& scene,
                                  const std::vector<InstanceOffsets>& offsets) {
  std::vector<Variant> variants(scene.nodes.size());
  for (std::size_t n = 0; n < scene.nodes.size(); ++n) {
    const int mesh = scene.nodes[n].mesh;
    if (mesh < 0) continue;
    variants[n].assign(scene.meshes[static_cast<std::size_t>(mesh)].primitives.size(), nullptr);
  }
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    if (offsets[i].empty()) continue;
    const scene::Instance& inst = scene.instances[i];
    variants[static_cast<std::size_t>(inst.node)][static_cast<std::size_t>(inst.primitive)] =
        &offsets[i];
  }
  return variants;
}

// Nodes whose mesh is edited get the attributes on it. Nodes sharing a mesh
// share it while their edits are bit-identical; the first node (by index)
// keeps the mesh, a node with different edits gets a copy (node.mesh
// re-pointed), an unedited one a copy without attributes.
void addEdits(GltfSource& src, BinBuilder& bin, const scene::Scene& scene,
              const std::vector<InstanceOffsets>& offsets, std::size_t columns) {
  if (!src.json.contains("meshes") || !src.json.contains("nodes")) return;
  const std::vector<Variant> nodeVariant = nodeVariants(scene, offsets);
  json& meshes = src.json["meshes"];
  const json original = meshes;  // copies start from the un-edited meshes
  std::vector<std::vector<std::pair<Variant, std::size_t>>> used(scene.meshes.size());
  for (std::size_t n = 0; n < scene.nodes.size(); ++n) {
    const int mesh = scene.nodes[n].mesh;
    if (mesh < 0) continue;
    auto& variants = used[static_cast<std::size_t>(mesh)];
    const Variant& want = nodeVariant[n];
    const auto found = std::find_if(variants.begin(), variants.end(),
                                    [&](const auto& v) { return sameVariant(v.first, want); });
    std::size_t target = static_cast<std::size_t>(mesh);
    if (found != variants.end()) {
      target = found->second;
    } else {
      if (!variants.empty()) {
        meshes.push_back(original[static_cast<std::size_t>(mesh)]);
        target = meshes.size() - 1;
      }
      variants.emplace_back(want, target);
      for (std::size_t p = 0; p < want.size(); ++p) {
        if (!want[p]) continue;
        const std::size_t gp = detail::gltfPrimitiveIndex(src.model, mesh, static_cast<int>(p));
        addOffsetAttributes(src.json, bin, meshes[target], gp, *want[p], columns);
      }
    }
    src.json["nodes"][n]["mesh"] = target;
  }
}

// A relative URI for a file name: RFC 3986 unreserved characters as they
// are, everything else percent-encoded (glTF URIs are URIs).
std::string uriOf(const std::string& name) {
  std::string uri;
  for (const char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      uri += static_cast<char>(c);
    } else {
      char escaped[4];
      std::snprintf(escaped, sizeof escaped, "%%%02X", c);
      uri += escaped;
    }
  }
  return uri;
}

void createParent(const fs::path& path) {
  if (!path.has_parent_path()) return;
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec)
    throw Error("--export " + path.string() + ": cannot create its folder: " + ec.message(),
                Error::Kind::Runtime);
}

}  // namespace

bool isGltfJsonPath(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".gltf";
}

void writeEditedScene(const fs::path& path, const scene::Scene& scene, const session::Shot& shot,
                      const session::OffsetStore& store, const bake::MToonBake* mtoon,
                      const bake::FaceMap* faceMap) {
  GltfSource src = detail::readGltfSource(scene.source);
  detail::requireSameMeshes(src, scene);
  const std::vector<InstanceOffsets> offsets = gatherOffsets(scene, store);
  const bool hadBuffers = src.json.contains("buffers");
  BinBuilder bin;
  try {
    mergeBuffers(src, bin);
    embedImages(src, bin);
    stripOldOffsets(src.json);
    addEdits(src, bin, scene, offsets, store.columns().size());
    if (mtoon) addMToonMaterials(src.json, bin, *mtoon);
    const json faceMapMeta = faceMap ? addFaceMapImages(src.json, bin, *faceMap) : json();
    const bool withBin = hadBuffers || !bin.bytes.empty();
    src.json.erase("buffers");
    const bool glb = !isGltfJsonPath(path);
    const fs::path binPath = fs::path(path).replace_extension(".bin");
    if (withBin) {
      json buffer = {{"byteLength", bin.bytes.size()}};
      if (!glb) buffer["uri"] = uriOf(binPath.filename().string());
      src.json["buffers"] = json::array({std::move(buffer)});
    }
    json metadata = exportMetadata(shot, store, defaultSceneIndex(src.json));
    metadata["offset_attributes"] = offsetListing(src.json);
    metadata["offset_attributes_rule"] =
        "the file carries offset_attributes.attributes _LOCSHADE_OFFSET_<n> attributes in all; "
        "each listed primitive carries `attributes` of them, whose values hash to `checksum` "
        "(docs/export-metadata.md); a reader that finds fewer or other values than listed has "
        "a file whose offsets were stripped or changed";
    if (mtoon) metadata["mtoon"] = mtoonJson(*mtoon);
    if (faceMap) metadata["face_map"] = faceMapMeta;
    attachMetadata(src.json, std::move(metadata));
    createParent(path);
    if (glb) {
      io::writeFileAtomically(
          path, io::glbBytes(src.json, bin.bytes, withBin, "--export " + path.string()));
    } else {
      // The buffer first, so a reader that finds the .gltf finds its .bin whole.
      if (withBin)
        io::writeFileAtomically(
            binPath,
            std::string_view(reinterpret_cast<const char*>(bin.bytes.data()), bin.bytes.size()));
      io::writeFileAtomically(path, src.json.dump(1) + "\n");
    }
  } catch (const json::exception& e) {
    throw Error(src.name + ": " + e.what());
  }
}

}  // namespace locshade::replay
