#include "scene/load.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <exception>
#include <span>
#include <string_view>

#include "error.h"
#include "scene/load_accessor.h"
#include "scene/load_animation.h"
#include "scene/load_context.h"
#include "scene/load_files.h"
#include "scene/load_format.h"
#include "scene/load_image.h"
#include "scene/load_json.h"
#include "scene/load_mesh.h"
#include "scene/load_nodes.h"

namespace locshade::scene {

namespace {

namespace fs = std::filesystem;
using detail::LoadContext;

// Required extensions we honour (or may ignore without misreading data).
constexpr std::array<std::string_view, 3> kSupportedRequired = {
    "KHR_lights_punctual", "KHR_materials_unlit", "KHR_materials_emissive_strength"};

std::vector<unsigned char> readMainFile(const fs::path& file, const std::string& name) {
  std::vector<unsigned char> bytes;
  std::string why;
  if (!detail::readRegularFile(file, kMaxFileBytes, true, bytes, why)) {
    throw Error(name + ": cannot read: " + why, Error::Kind::Runtime);
  }
  return bytes;
}

bool isGlb(std::span<const unsigned char> bytes) {
  return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  std::replace(text.begin(), text.end(), '\n', ';');
  return text;
}

[[noreturn]] void parseFailed(const std::string& name, const std::string& err,
                              const detail::FileGate& gate) {
  std::string message = err.empty() ? "not a valid glTF file" : trimmed(err);
  for (const auto& refusal : gate.refusals) message += "; " + refusal;
  throw Error(name + ": " + detail::abbreviated(message));  // tinygltf quotes a data: URI whole
}

// tinygltf parses the JSON and reads external files through `gate`; images
// are captured undecoded. Its err text on success is ignored: it also flags
// valid files (a skin without inverseBindMatrices), and every field we use is
// checked again by the conversion.
tinygltf::Model parseModel(std::span<const unsigned char> bytes, const std::string& name,
                           detail::FileGate& gate) {
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks(detail::gateCallbacks(gate));
  loader.SetImageLoader(&detail::captureImageBytes, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const auto size = static_cast<unsigned int>(bytes.size());  // <= kMaxFileBytes
  bool ok = false;
  try {
    ok = isGlb(bytes)
             ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), size, gate.baseDir)
             : loader.LoadASCIIFromString(&model, &err, &warn,
                                          reinterpret_cast<const char*>(bytes.data()), size,
                                          gate.baseDir);
  } catch (const std::exception& e) {
    parseFailed(name, std::string("parser failed: ") + e.what(), gate);
  }
  if (!ok) parseFailed(name, err, gate);
  return model;
}

void checkShape(std::span<const unsigned char> bytes, const std::string& name) {
  if (auto other = detail::otherFormatProblem(bytes, name)) throw Error(name + ": " + *other);
  if (bytes.size() > kMaxFileBytes) {
    throw Error(name + ": is " + std::to_string(bytes.size()) + " bytes, over the cap of " +
                std::to_string(kMaxFileBytes));
  }
  // The GLB container first: tinygltf trusts its chunk lengths (see glbLayoutProblem).
  if (isGlb(bytes)) {
    if (auto problem = detail::glbLayoutProblem(bytes)) throw Error(name + ": " + *problem);
  }
  if (auto problem = detail::jsonShapeProblem(isGlb(bytes) ? detail::glbJsonChunk(bytes) : bytes)) {
    throw Error(name + ": " + *problem);
  }
}

void checkRequiredExtensions(const LoadContext& ctx) {
  for (const auto& ext : ctx.model.extensionsRequired) {
    if (std::find(kSupportedRequired.begin(), kSupportedRequired.end(), ext) ==
        kSupportedRequired.end()) {
      ctx.fail("extensionsRequired", "'" + ext + "' is not supported");
    }
  }
}

Scene convert(const LoadContext& ctx, const fs::path& file) {
  checkRequiredExtensions(ctx);
  detail::checkAccessorTotal(ctx);
  for (std::size_t i = 0; i < ctx.model.bufferViews.size(); ++i) {
    detail::bufferViewBytes(ctx, static_cast<int>(i), "bufferViews");
  }
  Scene scene;
  scene.source = file;
  const auto textures = detail::loadBaseColorTextures(ctx);
  scene.materials = detail::loadMaterials(ctx);
  scene.meshes = detail::loadMeshes(ctx, scene.materials, textures);
  scene.lights = detail::loadLights(ctx);
  std::vector<int> cameraRemap;
  scene.cameras = detail::loadCameras(ctx, cameraRemap);
  scene.skins = detail::loadSkins(ctx);
  scene.nodes = detail::loadNodes(ctx, scene.meshes, scene.skins, cameraRemap, scene.lights.size());
  scene.roots = detail::loadRoots(ctx, scene.nodes);
  scene.animations = detail::loadAnimations(ctx, scene.nodes, scene.meshes);
  scene.instances = detail::collectInstances(scene.nodes, scene.roots, scene.meshes);
  return scene;
}

// The shared path of load and loadFromMemory: `gate` holds the folder.
Scene loadBytes(std::span<const unsigned char> bytes, const std::string& name,
                detail::FileGate& gate, const fs::path& source) {
  const tinygltf::Model model = parseModel(bytes, name, gate);
  const LoadContext ctx{model, name, gate.refusals};
  return convert(ctx, source);
}

}  // namespace

Scene load(const fs::path& file) {
  const std::string name = file.string();
  const auto bytes = readMainFile(file, name);
  checkShape(bytes, name);
  detail::FileGate gate;
  try {
    gate = detail::makeGate(file);
  } catch (const fs::filesystem_error& e) {
    throw Error(name + ": cannot resolve its folder: " + e.what(), Error::Kind::Runtime);
  }
  return loadBytes(bytes, name, gate, file);
}

Scene loadFromMemory(std::span<const unsigned char> bytes, const std::string& name,
                     const fs::path& folder) {
  checkShape(bytes, name);
  detail::FileGate gate;
  try {
    gate = detail::makeFolderGate(folder);
  } catch (const fs::filesystem_error& e) {
    throw Error(name + ": cannot resolve the folder " + folder.string() + ": " + e.what(),
                Error::Kind::Runtime);
  }
  return loadBytes(bytes, name, gate, name);
}

}  // namespace locshade::scene
