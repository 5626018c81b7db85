#include "replay/gltf_source.h"

#include <algorithm>
#include <cstring>
#include <exception>
#include <span>

#include "error.h"
#include "scene/load.h"
#include "scene/load_files.h"
#include "scene/load_image.h"
#include "scene/load_json.h"

namespace locshade::replay::detail {
namespace {

namespace fs = std::filesystem;
namespace sd = scene::detail;

bool isGlb(std::span<const unsigned char> bytes) {
  return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
}

std::string withRefusals(std::string message, const std::vector<std::string>& refusals) {
  for (const auto& refusal : refusals) message += "; " + refusal;
  return message;
}

// tinygltf through the loader's gate, images captured undecoded (as scene::load).
void parseModel(const std::vector<unsigned char>& bytes, sd::FileGate& gate, GltfSource& out) {
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks(sd::gateCallbacks(gate));
  loader.SetImageLoader(&sd::captureImageBytes, nullptr);
  std::string err, warn;
  const auto size = static_cast<unsigned int>(bytes.size());  // <= kMaxFileBytes
  bool ok = false;
  try {
    ok = isGlb(bytes) ? loader.LoadBinaryFromMemory(&out.model, &err, &warn, bytes.data(), size,
                                                    gate.baseDir)
                      : loader.LoadASCIIFromString(&out.model, &err, &warn,
                                                   reinterpret_cast<const char*>(bytes.data()),
                                                   size, gate.baseDir);
  } catch (const std::exception& e) {
    err = std::string("parser failed: ") + e.what();
  }
  if (!ok) {
    throw Error(withRefusals(out.name + ": " + (err.empty() ? "not a valid glTF file" : err),
                             gate.refusals));
  }
}

// The JSON text as written; a GLB's chunk may end in padding.
nlohmann::json parseJson(std::span<const unsigned char> text, const std::string& name) {
  while (!text.empty() && (text.back() == 0 || text.back() == ' '))
    text = text.first(text.size() - 1);
  try {
    return nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::exception& e) {
    throw Error(name + ": " + e.what());
  }
}

}  // namespace

GltfSource readGltfSource(const fs::path& file) {
  GltfSource out;
  out.name = file.string();
  std::vector<unsigned char> bytes;
  std::string why;
  if (!sd::readRegularFile(file, scene::kMaxFileBytes, true, bytes, why)) {
    throw Error(out.name + ": cannot read: " + why, Error::Kind::Runtime);
  }
  const std::span<const unsigned char> all(bytes);
  const auto text = isGlb(all) ? sd::glbJsonChunk(all) : all;
  if (auto problem = sd::jsonShapeProblem(text)) throw Error(out.name + ": " + *problem);
  sd::FileGate gate;
  try {
    gate = sd::makeGate(file);
  } catch (const fs::filesystem_error& e) {
    throw Error(out.name + ": cannot resolve its folder: " + e.what(), Error::Kind::Runtime);
  }
  parseModel(bytes, gate, out);
  out.json = parseJson(text, out.name);
  if (!out.json.is_object()) throw Error(out.name + ": the JSON is not an object");
  out.refusals = gate.refusals;
  return out;
}

std::size_t gltfPrimitiveIndex(const tinygltf::Model& model, int mesh, int kept) {
  const auto& primitives = model.meshes[static_cast<std::size_t>(mesh)].primitives;
  int seen = -1;
  for (std::size_t p = 0; p < primitives.size(); ++p) {
    const int mode = primitives[p].mode;
    if ((mode == -1 || mode == TINYGLTF_MODE_TRIANGLES) && ++seen == kept) return p;
  }
  return primitives.size();  // unreachable for a Scene loaded from this file
}

void requireSameMeshes(const GltfSource& source, const scene::Scene& scene) {
  const auto changed = [&](const std::string& what) {
    throw Error(source.name + ": changed since it was loaded (" + what + ")", Error::Kind::Runtime);
  };
  const auto& model = source.model;
  if (model.meshes.size() != scene.meshes.size()) changed("mesh count");
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const auto& prims = model.meshes[m].primitives;
    const auto kept =
        static_cast<std::size_t>(std::count_if(prims.begin(), prims.end(), [](const auto& p) {
          return p.mode == -1 || p.mode == TINYGLTF_MODE_TRIANGLES;
        }));
    if (kept != scene.meshes[m].primitives.size()) changed("meshes[" + std::to_string(m) + "]");
    for (std::size_t k = 0; k < kept; ++k) {
      const auto& prim = prims[gltfPrimitiveIndex(model, static_cast<int>(m), static_cast<int>(k))];
      const auto it = prim.attributes.find("POSITION");
      if (it == prim.attributes.end() || it->second < 0 ||
          static_cast<std::size_t>(it->second) >= model.accessors.size() ||
          model.accessors[static_cast<std::size_t>(it->second)].count !=
              scene.meshes[m].primitives[k].vertexCount()) {
        changed("meshes[" + std::to_string(m) + "] vertex count");
      }
    }
  }
  if (model.nodes.size() != scene.nodes.size()) changed("node count");
  for (std::size_t n = 0; n < scene.nodes.size(); ++n) {
    if (model.nodes[n].mesh != scene.nodes[n].mesh)
      changed("nodes[" + std::to_string(n) + "].mesh");
  }
}

std::string offsetAttribute(std::size_t n) {
  return kOffsetPrefix + std::to_string(n);
}

}  // namespace locshade::replay::detail
