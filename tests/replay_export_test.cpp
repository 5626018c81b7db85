// The edited-scene export: a self-contained .glb that scene::load reads back,
// whose offset attributes give the editor's offsets bit for bit, and that
// Khronos glTF-Validator accepts without new errors (when Node.js has it).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "edit/light_keys.h"
#include "edit/stroke_log.h"
#include "error.h"
#include "io/glb.h"
#include "render/renderer.h"
#include "render/view.h"
#include "replay/import.h"
#include "replay/offset_checksum.h"
#include "replay/replay.h"
#include "replay/report.h"
#include "replay/version.h"
#include "scene/load.h"
#include "session/editor.h"
#include "session/shot.h"
#include "testing/assets.h"
#include "testing/gpu.h"

namespace locshade::replay {
namespace {

using session::Editor;
using session::resolveShot;
using session::Shot;
using session::StrokeRecord;

namespace fs = std::filesystem;
using nlohmann::json;

// A fresh folder for the running test, unique to this process: CTest runs
// this binary several times at once (one per validation mode), and
// testing::tempDir() is named after the test alone.
fs::path freshDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "-" + info->name();
  std::replace(name.begin(), name.end(), '/', '-');
  const fs::path dir =
      fs::temp_directory_path() / ("locshade-export-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::vector<unsigned char> readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The JSON chunk of a .glb, checking the container as it goes.
json glbJson(const fs::path& path) {
  const auto bytes = readBytes(path);
  EXPECT_GE(bytes.size(), 20u);
  if (bytes.size() < 20) return {};
  std::uint32_t header[5];
  std::memcpy(header, bytes.data(), sizeof header);
  EXPECT_EQ(std::memcmp(bytes.data(), "glTF", 4), 0);
  EXPECT_EQ(header[1], 2u);
  EXPECT_EQ(header[2], bytes.size());
  EXPECT_EQ(header[3] % 4, 0u);
  EXPECT_EQ(std::memcmp(bytes.data() + 16, "JSON", 4), 0);
  return json::parse(bytes.begin() + 20, bytes.begin() + 20 + header[3]);
}

// The JSON of a .gltf, or of a .glb's JSON chunk.
json glbOrGltfJson(const fs::path& path) {
  const auto bytes = readBytes(path);
  if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) return glbJson(path);
  return json::parse(bytes.begin(), bytes.end());
}

// A stroke log replayed by hand, so the test can compare against the Editor.
struct EditedShot {
  edit::StrokeLog log;
  scene::Scene scene;
  Shot shot;
  session::EditorSettings options;
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<Editor> editor;

  EditedShot(gpu::Context& context, const fs::path& strokes, const fs::path& scenePath)
      : log(edit::loadStrokeLog(strokes)),
        scene(scene::load(scenePath)),
        shot(resolveShot(log, scene, 16.0 / 9.0)) {
    render::RenderSettings settings;
    settings.width = 64;
    settings.height = 36;
    renderer = std::make_unique<render::Renderer>(context, scene, settings);
    editor = std::make_unique<Editor>(context, *renderer, shot, options);
    for (std::size_t i = 0; i < log.strokes.size(); ++i) editor->check(log.strokes[i], i);
    for (std::size_t i = 0; i < log.strokes.size(); ++i) editor->apply(log.strokes[i], i);
  }

  // Editor::keyframeOffsets trimmed to vertexCount * columns.
  std::vector<float> offsets(std::size_t instance, std::size_t keyframe) const {
    auto o = editor->keyframeOffsets(instance, keyframe);
    if (!o.empty()) {
      o.resize(scene.primitive(scene.instances[instance]).vertexCount() * editor->columns().size());
    }
    return o;
  }
};

bool bitEqual(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// Checks that `exported` reads back with the editor's offsets bit for bit;
// returns how many instances carry offsets.
std::size_t expectOffsetsRoundTrip(const EditedShot& edited, const fs::path& exported) {
  const scene::Scene reloaded = scene::load(exported);
  EXPECT_EQ(reloaded.instances.size(), edited.scene.instances.size());
  const auto imported = readEditedOffsets(reloaded);
  EXPECT_TRUE(imported.has_value());
  if (!imported || reloaded.instances.size() != edited.scene.instances.size()) return 0;
  EXPECT_EQ(imported->keyframes, edited.editor->keyframes());
  EXPECT_EQ(imported->columns, edited.editor->columns());
  EXPECT_EQ(imported->fps, edited.shot.fps);
  EXPECT_EQ(imported->animation, edited.shot.animation);
  std::size_t editedCount = 0;
  for (std::size_t i = 0; i < reloaded.instances.size(); ++i) {
    // The geometry is the input's.
    const auto& before = edited.scene.primitive(edited.scene.instances[i]);
    const auto& after = reloaded.primitive(reloaded.instances[i]);
    EXPECT_EQ(after.positions, before.positions) << "instance " << i;
    EXPECT_EQ(after.baseColors, before.baseColors) << "instance " << i;
    EXPECT_EQ(after.indices, before.indices) << "instance " << i;
    const auto& got = imported->offsets[i];
    if (edited.offsets(i, 0).empty()) {
      EXPECT_TRUE(got.empty()) << "instance " << i << " is unedited";
      continue;
    }
    ++editedCount;
    EXPECT_EQ(got.size(), edited.editor->keyframes().size()) << "instance " << i;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_TRUE(bitEqual(got[k], edited.offsets(i, k))) << "instance " << i << " keyframe " << k;
    }
  }
  return editedCount;
}

// The `_LOCSHADE_OFFSET_` attribute names of a primitive.
std::set<std::string> offsetNames(const json& primitive) {
  std::set<std::string> names;
  for (const auto& [name, accessor] : primitive.at("attributes").items()) {
    if (name.starts_with("_LOCSHADE_OFFSET_")) names.insert(name);
  }
  return names;
}

std::set<std::string> expectedNames(std::size_t count) {
  std::set<std::string> names;
  for (std::size_t n = 0; n < count; ++n) names.insert("_LOCSHADE_OFFSET_" + std::to_string(n));
  return names;
}

// Khronos glTF-Validator's errors on `file` ("CODE at POINTER: message"), or
// nullopt when Node.js or the gltf-validator package is not installed.
std::optional<std::multiset<std::string>> validatorErrors(const fs::path& file) {
  if (std::system("command -v node >/dev/null 2>&1") != 0) return std::nullopt;
  const fs::path dir = fs::temp_directory_path() / "locshade-validator";
  fs::create_directories(dir);
  const std::string stem =
      std::to_string(::getpid()) + "-" + std::to_string(std::hash<std::string>{}(file.string()));
  const fs::path script = dir / (stem + ".js");
  writeText(script, R"(
const fs = require('fs');
const path = require('path');
let validator;
try { validator = require('gltf-validator'); } catch (e) { process.exit(2); }
const [file, out] = process.argv.slice(2);
const external = (uri) => new Promise((resolve, reject) => {
  fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)),
              (error, data) => error ? reject(error.toString()) : resolve(new Uint8Array(data)));
});
validator.validateBytes(new Uint8Array(fs.readFileSync(file)),
                        {uri: file, maxIssues: 0, externalResourceFunction: external})
  .then((report) => fs.writeFileSync(out, JSON.stringify(report)))
  .catch((error) => { console.error(error); process.exit(3); });
)");
  const fs::path out = dir / (stem + ".json");
  const fs::path err = dir / (stem + ".err");
  const std::string command = "NODE_PATH=\"$(npm root -g 2>/dev/null)\" node '" + script.string() +
                              "' '" + file.string() + "' '" + out.string() + "' 2>'" +
                              err.string() + "'";
  const int status = std::system(command.c_str());
  if (WIFEXITED(status) && WEXITSTATUS(status) == 2) return std::nullopt;
  EXPECT_EQ(status, 0) << "the validator failed on " << file << "; see " << err;
  std::multiset<std::string> errors;
  if (status != 0) return errors;
  const json report = json::parse(readBytes(out));
  for (const json& m : report.at("issues").at("messages")) {
    if (m.at("severity") == 0) {
      errors.insert(m.at("code").get<std::string>() + " at " + m.value("pointer", "") + ": " +
                    m.at("message").get<std::string>());
    }
  }
  EXPECT_EQ(report.at("issues").at("numErrors"), errors.size());
  return errors;
}

// Expects the validator to find no error in `exported` that is not already
// in `input` (0 errors for a valid input); false when it is not installed.
bool expectNoNewErrors(const fs::path& input, const fs::path& exported) {
  const auto before = validatorErrors(input);
  const auto after = validatorErrors(exported);
  if (!before || !after) return false;
  std::string added;
  std::size_t count = 0;
  for (const auto& e : *after) {
    if (after->count(e) > before->count(e)) added += "\n  " + e, ++count;
  }
  EXPECT_EQ(count, 0u) << exported << " has errors its input has not:" << added;
  return true;
}

// Two keyframes of an animated, skinned scene, each painting one column.
const char* kAnimatedStrokes = R"({"locshade": 1, "units": "diagonal",
  "shading": {"threshold": 0.45, "specular_threshold": 0.85, "shininess": 20},
  "strokes": [
    {"frame": 0, "brush": "intensity", "magnitude": 0.4, "radius": 0.1, "samples": [{"vertex": 100}]},
    {"frame": 20, "brush": "intensity", "channel": "specular", "magnitude": -0.3, "radius": 0.1,
     "samples": [{"vertex": 200}]}]})";

// Three nodes share one quad (a point primitive comes first in the mesh, so
// the kept triangle primitive is glTF primitive 1); external .bin and .png.
void writeSharedQuad(const fs::path& dir) {
  const float positions[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const float normals[] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const float uvs[] = {0, 1, 1, 1, 1, 0, 0, 0};
  const std::uint16_t indices[] = {0, 1, 2, 0, 2, 3};
  std::ofstream bin(dir / "quad.bin", std::ios::binary);
  bin.write(reinterpret_cast<const char*>(positions), sizeof positions);
  bin.write(reinterpret_cast<const char*>(normals), sizeof normals);
  bin.write(reinterpret_cast<const char*>(uvs), sizeof uvs);
  bin.write(reinterpret_cast<const char*>(indices), sizeof indices);
  bin.close();
  const unsigned char png[] = {
      0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48,
      0x44, 0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x02, 0x00, 0x00,
      0x00, 0x90, 0x77, 0x53, 0xde, 0x00, 0x00, 0x00, 0x0c, 0x49, 0x44, 0x41, 0x54, 0x78,
      0x9c, 0x63, 0x38, 0xd0, 0xe0, 0x00, 0x00, 0x03, 0x84, 0x01, 0x81, 0x66, 0x5e, 0xe1,
      0x61, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
  std::ofstream(dir / "tex.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(png), sizeof png);
  writeText(dir / "quad.gltf", R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0, 1, 2]}],
  "nodes": [{"name": "left", "mesh": 0, "translation": [-2, 0, 0]},
            {"name": "middle", "mesh": 0},
            {"name": "right", "mesh": 0, "translation": [2, 0, 0]}],
  "meshes": [{"name": "quad", "primitives": [
    {"attributes": {"POSITION": 0}, "mode": 0},
    {"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3, "material": 0}]}],
  "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
  "textures": [{"source": 0}],
  "images": [{"uri": "tex.png"}],
  "buffers": [{"uri": "quad.bin", "byteLength": 140}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 96, "byteStride": 12, "target": 34962},
                  {"buffer": 0, "byteOffset": 96, "byteLength": 32, "target": 34962},
                  {"buffer": 0, "byteOffset": 128, "byteLength": 12, "target": 34963}],
  "accessors": [
    {"bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 4, "type": "VEC3",
     "min": [0, 0, 0], "max": [1, 1, 0]},
    {"bufferView": 0, "byteOffset": 48, "componentType": 5126, "count": 4, "type": "VEC3"},
    {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
    {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}]
})");
}

class ReplayExport : public locshade::testing::GpuTest {};

// Skinned and animated: CesiumMan (data: URI buffer, JPEG in a bufferView;
// the bundled copy has 210 validator errors of its own, non-normalised
// weights) and Fox (.glb, PNG in a bufferView, valid).
class ReplayExportAnimated : public ReplayExport,
                             public ::testing::WithParamInterface<const char*> {};

TEST_P(ReplayExportAnimated, RoundTripsBitForBit) {
  const fs::path dir = freshDir();
  writeText(dir / "strokes.json", kAnimatedStrokes);
  const fs::path input = locshade::testing::asset(GetParam());
  const EditedShot edited(context(), dir / "strokes.json", input);
  ASSERT_EQ(edited.editor->keyframes(), (std::vector<int>{0, 20}));
  ASSERT_EQ(edited.editor->columns().size(), 2u);
  const fs::path out = dir / "edited.glb";
  writeEditedScene(out, edited.scene, edited.shot, edited.editor->offsets());

  EXPECT_EQ(expectOffsetsRoundTrip(edited, out), 1u);
  const json gltf = glbJson(out);
  const json& primitive = gltf.at("meshes").at(0).at("primitives").at(0);
  EXPECT_EQ(offsetNames(primitive), expectedNames(4));  // 2 keyframes x 2 columns
  EXPECT_EQ(gltf.at("buffers").size(), 1u);
  EXPECT_FALSE(gltf.at("buffers").at(0).contains("uri"));
  for (const json& image : gltf.at("images")) EXPECT_FALSE(image.contains("uri"));

  const json& extras = gltf.at("extras").at("locshade");
  EXPECT_EQ(extras.at("version"), 1);
  EXPECT_EQ(extras.at("attribute_prefix"), "_LOCSHADE_OFFSET_");
  EXPECT_EQ(extras.at("fps"), 24.0);
  EXPECT_EQ(extras.at("animation"), 0);
  EXPECT_EQ(extras.at("keyframes"), json::parse(R"([{"frame": 0, "time": 0.0},
                                                    {"frame": 20, "time": 0.8333333333333334}])"));
  EXPECT_EQ(extras.at("columns"), json::parse(R"([{"light": 0, "channel": "diffuse"},
                                                   {"light": 0, "channel": "specular"}])"));
  // The log's shading, and (since the player) the engine's fixed shade level
  // and highlight colour.
  const json& shading = extras.at("shading");
  EXPECT_EQ(shading.at("threshold"), 0.45);
  EXPECT_EQ(shading.at("specular_threshold"), 0.85);
  EXPECT_EQ(shading.at("shininess"), 20.0);
  EXPECT_EQ(shading.at("tone"), "toon");
  EXPECT_EQ(shading.at("shade_level"), 0.4f);
  EXPECT_EQ(shading.at("highlight_color"), json::parse("[0.6000000238418579, 0.6000000238418579, "
                                                       "0.6000000238418579]"));
  // Camera and lights per frame (since the player: keys at every frame where
  // a value changes, was: at the keyframes). The default camera and light
  // hold still: a key at the first and one at the last frame.
  const int last = extras.at("frame_count").get<int>() - 1;
  ASSERT_EQ(extras.at("lights").size(), 1u);
  EXPECT_EQ(extras.at("lights").at(0).at("source"), "default");
  const json& lightKeys = extras.at("lights").at(0).at("keys");
  ASSERT_EQ(lightKeys.size(), 2u);
  EXPECT_EQ(lightKeys.at(0).at("frame"), 0);
  EXPECT_EQ(lightKeys.at(1).at("frame"), last);
  const json& camera = extras.at("camera");
  EXPECT_EQ(camera.at("source"), "default");
  EXPECT_EQ(camera.at("aspect"), 16.0 / 9.0);
  ASSERT_EQ(camera.at("keys").size(), 2u);
  EXPECT_GT(camera.at("keys").at(0).at("znear").get<double>(), 0.0);
  EXPECT_GT(camera.at("keys").at(0).at("zfar"), camera.at("keys").at(0).at("znear"));
  // Every scene carries the same metadata (readers that drop root extras
  // keep a scene's); locshade is the generator, the input's is kept.
  EXPECT_EQ(extras.at("scene"), 0);
  for (const json& s : gltf.at("scenes")) EXPECT_EQ(s.at("extras").at("locshade"), extras);
  const json original = glbOrGltfJson(input);
  EXPECT_EQ(gltf.at("asset").at("generator"), std::string("locshade-replay ") + kVersion);
  if (original.at("asset").contains("generator")) {
    EXPECT_EQ(gltf.at("asset").at("extras").at("source_generator"),
              original.at("asset").at("generator"));
  } else {
    EXPECT_FALSE(gltf.at("asset").contains("extras"));
  }

  // The accessors carry their exact range.
  const json& accessor =
      gltf.at("accessors")
          .at(primitive.at("attributes").at("_LOCSHADE_OFFSET_0").get<std::size_t>());
  const auto column0 = edited.offsets(0, 0);
  float lo = column0[0], hi = column0[0];
  for (std::size_t v = 0; v < column0.size(); v += 2)
    lo = std::min(lo, column0[v]), hi = std::max(hi, column0[v]);
  EXPECT_EQ(accessor.at("min").at(0).get<float>(), lo);
  EXPECT_EQ(accessor.at("max").at(0).get<float>(), hi);
  EXPECT_GT(hi, 0.0f);
  if (!expectNoNewErrors(input, out))
    GTEST_SKIP() << "Node.js with the gltf-validator package is not installed";
}

INSTANTIATE_TEST_SUITE_P(
    Assets, ReplayExportAnimated, ::testing::Values("CesiumMan/CesiumMan.gltf", "Fox/Fox.glb"),
    [](const auto& param) {
      return std::string(param.param).substr(0, std::string(param.param).find('/'));
    });

TEST_F(ReplayExport, SharedMeshIsCopiedPerDistinctEdit) {
  const fs::path dir = freshDir();
  writeSharedQuad(dir);
  const fs::path input = dir / "quad.gltf";
  writeText(dir / "strokes.json", R"({"locshade": 1, "strokes": [
    {"frame": 0, "brush": "intensity", "target": "left", "magnitude": 0.4, "radius": 2,
     "samples": [{"vertex": 0}]},
    {"frame": 0, "brush": "intensity", "target": "right", "magnitude": -0.3, "radius": 2,
     "samples": [{"vertex": 2}]}]})");
  const EditedShot edited(context(), dir / "strokes.json", input);
  ASSERT_EQ(edited.scene.instances.size(), 3u);
  const fs::path out = dir / "out" / "edited.glb";  // the folder is created
  writeEditedScene(out, edited.scene, edited.shot, edited.editor->offsets());

  EXPECT_EQ(expectOffsetsRoundTrip(edited, out), 2u);
  const json gltf = glbJson(out);
  // left keeps mesh 0 (edited), middle gets a plain copy, right an edited copy.
  ASSERT_EQ(gltf.at("meshes").size(), 3u);
  EXPECT_EQ(gltf.at("nodes").at(0).at("mesh"), 0);
  EXPECT_EQ(gltf.at("nodes").at(1).at("mesh"), 1);
  EXPECT_EQ(gltf.at("nodes").at(2).at("mesh"), 2);
  for (std::size_t m = 0; m < 3; ++m) {
    const json& prims = gltf.at("meshes").at(m).at("primitives");
    EXPECT_TRUE(offsetNames(prims.at(0)).empty()) << "the point primitive stays unedited";
    EXPECT_EQ(offsetNames(prims.at(1)), m == 1 ? expectedNames(0) : expectedNames(1))
        << "mesh " << m;
  }
  ASSERT_EQ(gltf.at("images").size(), 1u);
  EXPECT_EQ(gltf.at("images").at(0).at("mimeType"), "image/png");
  EXPECT_TRUE(gltf.at("images").at(0).contains("bufferView"));
  if (!expectNoNewErrors(input, out))
    GTEST_SKIP() << "Node.js with the gltf-validator package is not installed";
}

// runReplay writes the export; replaying onto that export and exporting
// again replaces its offsets instead of adding to them.
TEST_F(ReplayExport, ReplayWritesAndReexportsStaticGlb) {
  const fs::path dir = freshDir();
  writeText(dir / "strokes.json", R"({"locshade": 1, "units": "diagonal", "strokes": [
    {"frame": 0, "brush": "intensity", "magnitude": 0.4, "radius": 0.1, "samples": [{"vertex": 100}]}]})");
  ReplayOptions options;
  options.strokes = dir / "strokes.json";
  options.scene = locshade::testing::asset("static/spot.glb");
  options.outDir = dir / "run";
  options.width = 64;
  options.height = 36;
  options.writeFrames = false;
  options.exportPath = dir / "first.glb";
  runReplay(options);
  const scene::Scene first = scene::load(dir / "first.glb");
  const auto imported = readEditedOffsets(first);
  ASSERT_TRUE(imported.has_value());
  ASSERT_EQ(imported->offsets.size(), 1u);
  EXPECT_EQ(imported->offsets[0].size(), 1u);

  options.scene = dir / "first.glb";
  options.exportPath = dir / "second.glb";
  runReplay(options);
  const json gltf = glbJson(dir / "second.glb");
  EXPECT_EQ(offsetNames(gltf.at("meshes").at(0).at("primitives").at(0)), expectedNames(1));
  // The generator of the file first read survives the re-export.
  EXPECT_EQ(gltf.at("asset").at("generator"), std::string("locshade-replay ") + kVersion);
  EXPECT_EQ(gltf.at("asset").at("extras").at("source_generator"),
            "https://github.com/mikedh/trimesh");
  const auto again = readEditedOffsets(scene::load(dir / "second.glb"));
  ASSERT_TRUE(again.has_value());
  EXPECT_TRUE(bitEqual(again->offsets.at(0).at(0), imported->offsets[0][0]));
  // The input scene itself carries no offsets.
  EXPECT_FALSE(readEditedOffsets(scene::load(locshade::testing::asset("static/spot.glb"))));
  if (!expectNoNewErrors(options.scene, dir / "second.glb"))
    GTEST_SKIP() << "Node.js with the gltf-validator package is not installed";
}

// The value of per-frame keys at `frame` as a player samples them: linear
// between keys, held outside.
json sampleKeys(const json& keys, int frame, const std::string& field) {
  if (frame <= keys.front().at("frame").get<int>()) return keys.front().at(field);
  if (frame >= keys.back().at("frame").get<int>()) return keys.back().at(field);
  std::size_t b = 1;
  while (keys.at(b).at("frame").get<int>() <= frame) ++b;
  const json& ka = keys.at(b - 1);
  const json& kb = keys.at(b);
  const double t = double(frame - ka.at("frame").get<int>()) /
                   double(kb.at("frame").get<int>() - ka.at("frame").get<int>());
  const auto lerp = [t](double x, double y) { return x + t * (y - x); };
  if (!ka.at(field).is_array()) return lerp(ka.at(field), kb.at(field));
  json out = json::array();
  for (std::size_t i = 0; i < ka.at(field).size(); ++i)
    out.push_back(lerp(ka.at(field).at(i), kb.at(field).at(i)));
  return out;
}

json vec3Json(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

// A player that samples the camera and light keys gets, at every frame, the
// camera, clip planes and lights the engine shaded that frame with, exactly.
TEST_F(ReplayExport, CameraAndLightKeysGiveEveryFrameExactly) {
  const fs::path dir = freshDir();
  const fs::path input = locshade::testing::asset("CesiumMan/CesiumMan.gltf");
  const EditedShot edited(
      context(), locshade::testing::sourceDir() / "strokes" / "cesiumman-animated.json", input);
  const fs::path out = dir / "edited.glb";
  writeEditedScene(out, edited.scene, edited.shot, edited.editor->offsets());
  const json extras = glbJson(out).at("extras").at("locshade");
  const json& camera = extras.at("camera").at("keys");
  const json& light = extras.at("lights").at(0).at("keys");
  ASSERT_EQ(edited.shot.frameCount, 49);
  EXPECT_EQ(camera.size(), 2u);  // the default camera holds still
  EXPECT_EQ(light.size(), 49u);  // the log's light moves every frame
  EXPECT_EQ(extras.at("lights").at(0).at("source"), "log");
  for (int f = 0; f < edited.shot.frameCount; ++f) {
    const scene::Pose pose = edited.shot.poseAt(f);
    const render::FrameState state = edited.shot.frameState(f, pose);
    const render::ClipPlanes planes = render::clipPlanes(state.camera, edited.shot.bounds0);
    EXPECT_EQ(sampleKeys(camera, f, "eye"), vec3Json(state.camera.eye)) << "frame " << f;
    EXPECT_EQ(sampleKeys(camera, f, "target"), vec3Json(state.camera.target)) << "frame " << f;
    EXPECT_EQ(sampleKeys(camera, f, "up"), vec3Json(state.camera.up)) << "frame " << f;
    EXPECT_EQ(sampleKeys(camera, f, "yfov"), state.camera.yfov) << "frame " << f;
    EXPECT_EQ(sampleKeys(camera, f, "znear"), planes.znear) << "frame " << f;
    EXPECT_EQ(sampleKeys(camera, f, "zfar"), planes.zfar) << "frame " << f;
    EXPECT_EQ(sampleKeys(light, f, "direction"), vec3Json(state.lights.at(0).direction))
        << "frame " << f;
    EXPECT_EQ(sampleKeys(light, f, "color"), vec3Json(state.lights.at(0).color)) << "frame " << f;
  }
}

// The BIN chunk of a .glb (empty when it has none).
std::vector<unsigned char> glbBin(const fs::path& path) {
  const auto bytes = readBytes(path);
  std::uint32_t jsonLength = 0;
  std::memcpy(&jsonLength, bytes.data() + 12, 4);
  const std::size_t at = 20 + jsonLength;
  if (bytes.size() < at + 8) return {};
  std::uint32_t binLength = 0;
  std::memcpy(&binLength, bytes.data() + at, 4);
  return {bytes.begin() + static_cast<std::ptrdiff_t>(at + 8),
          bytes.begin() + static_cast<std::ptrdiff_t>(at + 8 + binLength)};
}

// A tool that keeps scene extras but drops the root's (as Blender and
// trimesh do) still hands back a file whose offsets import bit for bit.
TEST_F(ReplayExport, OffsetsImportFromTheDefaultSceneWithoutRootExtras) {
  const fs::path dir = freshDir();
  writeText(dir / "strokes.json", kAnimatedStrokes);
  const fs::path input = locshade::testing::asset("Fox/Fox.glb");
  const EditedShot edited(context(), dir / "strokes.json", input);
  writeEditedScene(dir / "edited.glb", edited.scene, edited.shot, edited.editor->offsets());
  json gltf = glbJson(dir / "edited.glb");
  const auto bin = glbBin(dir / "edited.glb");
  gltf.erase("extras");
  std::ofstream(dir / "scene-only.glb", std::ios::binary)
      << io::glbBytes(gltf, bin, true, "scene-only.glb");
  EXPECT_EQ(expectOffsetsRoundTrip(edited, dir / "scene-only.glb"), 1u);

  // A malformed scene copy is named in the error.
  gltf["scenes"][0]["extras"]["locshade"]["version"] = 7;
  std::ofstream(dir / "bad.glb", std::ios::binary) << io::glbBytes(gltf, bin, true, "bad.glb");
  try {
    readEditedOffsets(scene::load(dir / "bad.glb"));
    ADD_FAILURE() << "version 7 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scenes[0].extras.locshade.version"), std::string::npos)
        << e.what();
  }
  // Without either copy the file is not an export.
  gltf["scenes"][0].erase("extras");
  std::ofstream(dir / "plain.glb", std::ios::binary) << io::glbBytes(gltf, bin, true, "plain.glb");
  EXPECT_FALSE(readEditedOffsets(scene::load(dir / "plain.glb")).has_value());
}

}  // namespace
}  // namespace locshade::replay

namespace locshade::replay {
namespace {

// Keys beyond time: the export carries every light key and
// expression delta as offset attributes after the keyframes, the light keys'
// directions in extras.locshade.light_keys and each primitive's deltas in its
// extras.locshade_deltas; they read back bit for bit.
TEST_F(ReplayExport, LightKeysAndExpressionDeltasRoundTripBitForBit) {
  const fs::path dir = freshDir();
  const EditedShot lee(context(), locshade::testing::sourceDir() / "strokes/lee-light-orbit.json",
                       locshade::testing::asset("LeePerrySmith/LeePerrySmith.glb"));
  writeEditedScene(dir / "lee.glb", lee.scene, lee.shot, lee.editor->offsets());
  const auto leeBack = readEditedOffsets(scene::load(dir / "lee.glb"));
  ASSERT_TRUE(leeBack.has_value());
  const session::OffsetStore& store = lee.editor->offsets();
  ASSERT_EQ(leeBack->lightKeys.size(), 4u);
  ASSERT_EQ(leeBack->offsets[0].size(), 4u);
  const std::size_t n = lee.scene.primitive(lee.scene.instances[0]).vertexCount();
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(leeBack->lightKeys[k].direction, store.lightKeys()[k].direction) << "key " << k;
    EXPECT_EQ(leeBack->lightKeys[k].frame, store.lightKeys()[k].frame);
    std::vector<float> want = store.lightKeyOffsets(0, k);
    want.resize(n * store.columns().size());
    EXPECT_TRUE(bitEqual(leeBack->offsets[0][k], want)) << "light key " << k;
  }
  const json gltf = glbJson(dir / "lee.glb");
  EXPECT_EQ(gltf.at("extras").at("locshade").at("light_keys").size(), 4u);
  // The blend's exponent as a number (the one the engine blends with, 4 as
  // docs/export-metadata.md states) beside the formula, which states the same.
  const json& meta = gltf.at("extras").at("locshade");
  ASSERT_TRUE(meta.at("light_key_power").is_number()) << meta.at("light_key_power");
  EXPECT_EQ(meta.at("light_key_power").get<double>(), 4.0);
  EXPECT_EQ(meta.at("light_key_power").get<double>(), edit::kLightKeyPower);
  EXPECT_NE(
      meta.at("light_key_blend").get<std::string>().find("w_k = |d - k|^-4 / sum_j |d - k_j|^-4, "),
      std::string::npos)
      << meta.at("light_key_blend");
  // The importer refuses offsets made for another blend, or for none stated.
  const auto bin = glbBin(dir / "lee.glb");
  const auto importError = [&](const json& changed, const std::string& name) {
    std::ofstream(dir / name, std::ios::binary) << io::glbBytes(changed, bin, true, name);
    try {
      readEditedOffsets(scene::load(dir / name));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("imported");
  };
  json changed = gltf;
  changed["extras"]["locshade"]["light_key_power"] = 2.0;
  std::string message = importError(changed, "power-2.glb");
  EXPECT_NE(message.find("power-2.glb: extras.locshade.light_key_power: must be 4"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("got 2.0"), std::string::npos) << message;
  // an export from before the field: version 1's exponent, 4
  changed["extras"]["locshade"].erase("light_key_power");
  EXPECT_EQ(importError(changed, "no-power.glb"), "imported");

  const EditedShot robot(context(),
                         locshade::testing::sourceDir() / "strokes/robot-angry-brow.json",
                         locshade::testing::asset("RobotExpressive/RobotExpressive.glb"));
  writeEditedScene(dir / "robot.glb", robot.scene, robot.shot, robot.editor->offsets());
  const auto robotBack = readEditedOffsets(scene::load(dir / "robot.glb"));
  ASSERT_TRUE(robotBack.has_value());
  const session::OffsetStore& faces = robot.editor->offsets();
  ASSERT_EQ(faces.deltas().size(), 1u);
  const std::size_t i = faces.deltas()[0].instance;
  EXPECT_EQ(robotBack->deltaTargets[i], std::vector<int>{faces.deltas()[0].target});
  ASSERT_EQ(robotBack->offsets[i].size(), 1u);
  std::vector<float> want = faces.deltaOffsets(0);
  want.resize(robot.scene.primitive(robot.scene.instances[i]).vertexCount() *
              faces.columns().size());
  EXPECT_TRUE(bitEqual(robotBack->offsets[i][0], want));
  for (std::size_t j = 0; j < robotBack->offsets.size(); ++j)
    EXPECT_TRUE(j == i || robotBack->offsets[j].empty()) << "instance " << j;
  const json r = glbJson(dir / "robot.glb");
  EXPECT_EQ(r.at("extras").at("locshade").at("expressions").at(0).at("expression"), "Angry");
}

// What the file carries, listed twice (the mesh's extras.locshade_primitives
// and extras.locshade.offset_attributes): a reader finds a file whose offset
// attributes another tool stripped (Blender's default export keeps the
// extras and drops the attributes) or changed, and reads the delta table
// from the mesh's extras where a tool dropped the primitive's.
TEST_F(ReplayExport, StrippedOrChangedOffsetsAreRefusedAndDeltasSurviveInMeshExtras) {
  const fs::path dir = freshDir();
  const EditedShot robot(context(),
                         locshade::testing::sourceDir() / "strokes/robot-angry-brow.json",
                         locshade::testing::asset("RobotExpressive/RobotExpressive.glb"));
  writeEditedScene(dir / "robot.glb", robot.scene, robot.shot, robot.editor->offsets());
  const json gltf = glbJson(dir / "robot.glb");
  const auto bin = glbBin(dir / "robot.glb");
  const json& listing = gltf.at("extras").at("locshade").at("offset_attributes");
  ASSERT_EQ(listing.at("attributes"), 1);
  ASSERT_EQ(listing.at("primitives").size(), 1u);
  const std::size_t mesh = listing.at("primitives")[0].at("mesh");
  const json& listed = gltf.at("meshes").at(mesh).at("extras").at("locshade_primitives").at(0);
  EXPECT_EQ(listed.at("checksum"), listing.at("primitives")[0].at("checksum"));
  EXPECT_EQ(listed.at("deltas"), json::parse(R"([{"target": 0, "key": 0}])"));
  EXPECT_EQ(gltf.at("scenes").at(0).at("extras").at("locshade").at("offset_attributes"), listing);

  const auto write = [&](const json& changed, const std::string& name) {
    std::ofstream(dir / name, std::ios::binary) << io::glbBytes(changed, bin, true, name);
    return dir / name;
  };
  const auto importError = [&](const fs::path& path) {
    try {
      readEditedOffsets(scene::load(path));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("imported");
  };
  // the primitive's table gone (Blender keeps mesh extras, not primitive extras)
  json noPrimitiveExtras = gltf;
  json& prim = noPrimitiveExtras["meshes"][mesh]["primitives"][0];
  prim["extras"].erase("locshade_deltas");
  const auto back = readEditedOffsets(scene::load(write(noPrimitiveExtras, "mesh-extras.glb")));
  ASSERT_TRUE(back.has_value());
  const session::OffsetStore& faces = robot.editor->offsets();
  EXPECT_EQ(back->deltaTargets[faces.deltas()[0].instance], std::vector<int>{0});

  // every offset attribute stripped, the extras kept: refused, naming Blender's option
  json stripped = noPrimitiveExtras;
  stripped["meshes"][mesh]["primitives"][0]["attributes"].erase("_LOCSHADE_OFFSET_0");
  std::string message = importError(write(stripped, "stripped.glb"));
  EXPECT_NE(message.find("stripped.glb: meshes[" + std::to_string(mesh) +
                         "].primitives[0]: 0 of the 1 offset attributes"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("Include -> Attributes"), std::string::npos) << message;
  // the same with the mesh's extras gone too: the metadata's total says so
  stripped["meshes"][mesh].erase("extras");
  message = importError(write(stripped, "stripped-all.glb"));
  EXPECT_NE(message.find("extras.locshade.offset_attributes: the file should carry 1"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("export_attributes=True"), std::string::npos) << message;

  // a value changed: the checksum says so
  json changed = gltf;
  changed["meshes"][mesh]["extras"]["locshade_primitives"][0]["checksum"] = "fnv1a32:00000000";
  message = importError(write(changed, "changed.glb"));
  EXPECT_NE(message.find("hash to fnv1a32:"), std::string::npos) << message;
  EXPECT_NE(message.find("were changed after locshade wrote them"), std::string::npos) << message;
}

// offsetChecksum({0: [0.5, -0.25, 0], 1: [1]}), also computed by hand in
// Python from docs/export-metadata.md's definition.
constexpr const char* kChecksumOfExample = "a0a3b8b4";

TEST(OffsetChecksum, IgnoresOrderAndRepetitionAndSeesEveryValueAndAttribute) {
  const std::map<std::size_t, std::vector<float>> a{{0, {0.5f, -0.25f, 0.0f}}, {1, {1.0f}}};
  const std::string h = offsetChecksum(a);
  EXPECT_EQ(h.size(), std::string("fnv1a32:").size() + 8);
  // Blender reorders vertices and splits them at seams: same distinct values
  EXPECT_EQ(offsetChecksum({{0, {0.0f, 0.5f, -0.25f, 0.5f}}, {1, {1.0f, 1.0f}}}), h);
  EXPECT_NE(offsetChecksum({{0, {0.5f, -0.25f, 0.001f}}, {1, {1.0f}}}), h);
  EXPECT_NE(offsetChecksum({{0, {0.5f, -0.25f, 0.0f}}}), h);
  EXPECT_NE(offsetChecksum({{0, {0.5f, -0.25f, 0.0f}}, {2, {1.0f}}}), h);
  // -0 and +0 are other bits (a reader that rewrites them changed the file)
  EXPECT_NE(offsetChecksum({{0, {0.5f, -0.25f, -0.0f}}, {1, {1.0f}}}), h);
  // the value the web player's twin (web/common/metadata.js) is checked against
  EXPECT_EQ(h, "fnv1a32:" + std::string(kChecksumOfExample));
}

}  // namespace
}  // namespace locshade::replay

namespace locshade::replay {
namespace {

// An expression-keyed export through Blender and back (scripts/blender-test.sh
// sets LOCSHADE_BLENDER_ROUND_TRIP to a folder with export.glb, Blender's
// re-export kept.glb (Include -> Attributes) and stripped.glb (its defaults);
// elsewhere the test is skipped). Blender renumbers meshes, reorders and
// splits vertices and drops primitive extras: the importer still reads every
// offset bit for bit (each of Blender's vertices has the offsets of the
// export's vertex at the same position) and the delta table from the mesh's
// extras, and refuses the stripped file naming Blender's option.
TEST(BlenderRoundTrip, OffsetsAndDeltasReadBackBitForBitAndStrippedIsRefused) {
  const char* env = std::getenv("LOCSHADE_BLENDER_ROUND_TRIP");
  if (!env)
    GTEST_SKIP() << "LOCSHADE_BLENDER_ROUND_TRIP is not set (scripts/blender-test.sh sets it)";
  const fs::path dir = env;
  const scene::Scene original = scene::load(dir / "export.glb");
  const scene::Scene kept = scene::load(dir / "kept.glb");
  const auto a = readEditedOffsets(original);
  const auto b = readEditedOffsets(kept);
  ASSERT_TRUE(a.has_value());
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->keyframes, a->keyframes);
  EXPECT_EQ(b->columns, a->columns);
  // the edited primitives, matched by their positions' bits
  using Key = std::array<std::uint32_t, 3>;
  const auto keyOf = [](glm::vec3 p) {
    return Key{std::bit_cast<std::uint32_t>(p.x), std::bit_cast<std::uint32_t>(p.y),
               std::bit_cast<std::uint32_t>(p.z)};
  };
  std::size_t editedA = 0, editedB = 0, compared = 0, ambiguous = 0;
  std::map<Key, std::vector<float>> at;  // position -> the export's offsets there (all keys)
  std::set<Key> differing;               // positions whose export vertices disagree
  std::vector<int> targets;              // the export's delta table (one edited primitive)
  for (std::size_t i = 0; i < original.instances.size(); ++i) {
    if (a->offsets[i].empty()) continue;
    ++editedA;
    targets = a->deltaTargets[i];
    EXPECT_FALSE(targets.empty());
    const scene::Primitive& prim = original.primitive(original.instances[i]);
    const std::size_t columns = a->columns.size();
    for (std::size_t v = 0; v < prim.vertexCount(); ++v) {
      std::vector<float> values;
      for (const auto& key : a->offsets[i])
        values.insert(values.end(), key.begin() + static_cast<std::ptrdiff_t>(v * columns),
                      key.begin() + static_cast<std::ptrdiff_t>((v + 1) * columns));
      const auto [it, fresh] = at.emplace(keyOf(prim.positions[v]), values);
      if (!fresh && !bitEqual(it->second, values)) differing.insert(it->first);
    }
  }
  for (std::size_t i = 0; i < kept.instances.size(); ++i) {
    if (b->offsets[i].empty()) continue;
    ++editedB;
    EXPECT_EQ(b->deltaTargets[i], targets)
        << "instance " << i << ": the delta table from the mesh's extras";
    const scene::Primitive& prim = kept.primitive(kept.instances[i]);
    const std::size_t columns = b->columns.size();
    for (std::size_t v = 0; v < prim.vertexCount(); ++v) {
      const Key key = keyOf(prim.positions[v]);
      const auto found = at.find(key);
      ASSERT_NE(found, at.end()) << "Blender's vertex " << v << " is at no position of the export";
      if (differing.count(key)) {
        ++ambiguous;
        continue;
      }
      std::vector<float> values;
      for (const auto& k : b->offsets[i])
        values.insert(values.end(), k.begin() + static_cast<std::ptrdiff_t>(v * columns),
                      k.begin() + static_cast<std::ptrdiff_t>((v + 1) * columns));
      EXPECT_TRUE(bitEqual(values, found->second)) << "Blender's vertex " << v;
      ++compared;
    }
  }
  EXPECT_EQ(editedB, editedA);
  EXPECT_GT(compared, 100u);
  EXPECT_LE(ambiguous, compared / 100);
  // Blender's defaults drop the attributes and keep the extras
  try {
    readEditedOffsets(scene::load(dir / "stripped.glb"));
    ADD_FAILURE() << "stripped.glb was read as an export";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Include -> Attributes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0 of the 1 offset attributes"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace locshade::replay
