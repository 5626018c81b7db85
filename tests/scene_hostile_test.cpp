// scene::load on hostile files not covered by scene_load_test: broken GLB
// containers, directories as URIs, huge data: URIs and non-finite floats in
// every float attribute the loader decodes. Each must give a locshade::Error
// whose message names the file and the field or value (or load with a
// documented repair), never crash, and never read outside the asset folder.
#include <sys/mman.h>
#include <sys/resource.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "error.h"
#include "scene/load.h"
#include "testing/assets.h"
#include "testing/base64.h"
#include "testing/gltf_builder.h"

namespace {

namespace fs = std::filesystem;
using locshade::Error;
using locshade::scene::load;
using locshade::scene::Scene;
using nlohmann::json;

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

using locshade::testing::base64;
using locshade::testing::glbFile;
using locshade::testing::GltfBuilder;
using locshade::testing::kFloat;
using locshade::testing::kUShort;
using locshade::testing::skinnedBuilder;
using locshade::testing::tinyBmp;
using locshade::testing::triangleBuilder;
using locshade::testing::writeBytes;
using locshade::testing::writeText;

// The message of the Error that loading `file` throws ("" if it loads).
std::string loadError(const fs::path& file) {
  try {
    load(file);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::InvalidInput) << e.what();
    return e.what();
  }
  return "";
}

// Expects loading `file` to fail with a message holding the file name and
// every one of `needles`.
void expectError(const fs::path& file, std::initializer_list<std::string> needles) {
  const std::string message = loadError(file);
  ASSERT_FALSE(message.empty()) << file << " loaded";
  EXPECT_NE(message.find(file.filename().string()), std::string::npos) << message;
  for (const auto& needle : needles) {
    EXPECT_NE(message.find(needle), std::string::npos)
        << "wanted '" << needle << "' in: " << message;
  }
}

void expectGltfError(const json& doc, std::initializer_list<std::string> needles) {
  expectError(writeText(locshade::testing::tempDir() / "model.gltf", doc.dump()), needles);
}

void expectGlbError(std::span<const unsigned char> bytes,
                    std::initializer_list<std::string> needles) {
  expectError(writeBytes(locshade::testing::tempDir() / "model.glb", bytes), needles);
}

void put32(std::vector<unsigned char>& bytes, std::size_t at, std::uint32_t value) {
  std::memcpy(bytes.data() + at, &value, 4);
}

std::uint32_t get32(const std::vector<unsigned char>& bytes, std::size_t at) {
  std::uint32_t value = 0;
  std::memcpy(&value, bytes.data() + at, 4);
  return value;
}

// ---- GLB container -------------------------------------------------------------

TEST(SceneHostile, WellFormedGlbLoads) {
  const auto file = writeBytes(locshade::testing::tempDir() / "model.glb", triangleBuilder().glb());
  const Scene scene = load(file);
  ASSERT_EQ(scene.instances.size(), 1u);
  EXPECT_EQ(scene.primitive(scene.instances[0]).positions.size(), 3u);
}

TEST(SceneHostile, GlbHeaderOnlyIsAnError) {
  std::vector<unsigned char> glb = triangleBuilder().glb();
  glb.resize(12);
  put32(glb, 8, 12);
  expectGlbError(glb, {"GLB", "12 bytes"});
}

TEST(SceneHostile, GlbCutInsideTheJsonChunkIsAnError) {
  std::vector<unsigned char> glb = triangleBuilder().glb();
  const std::uint32_t jsonLength = get32(glb, 12);
  glb.resize(20 + jsonLength / 2);
  // The header's length still says the whole file: it disagrees with the size.
  expectGlbError(glb, {"length " + std::to_string(get32(glb, 8)), std::to_string(glb.size())});
  // With the total length fixed up, the JSON chunk itself overruns the file.
  put32(glb, 8, static_cast<std::uint32_t>(glb.size()));
  expectGlbError(glb, {"chunk 0 (JSON)", "chunkLength " + std::to_string(jsonLength)});
  // With both fixed up, the JSON text is cut: a parse error.
  put32(glb, 12, jsonLength / 2);
  expectGlbError(glb, {"parse error"});
}

// Loader bug fixed with this test (load_json.h, glbLayoutProblem): tinygltf
// 2.7.0 checks jsonEnd + binLength <= length, forgetting the BIN chunk's
// 8-byte header, so a file cut up to 8 bytes inside its BIN chunk (header
// length fixed up) loaded, its buffer copied from past the end of the bytes.
TEST(SceneHostile, GlbCutInsideTheBinChunkIsAnError) {
  const std::vector<unsigned char> whole = triangleBuilder().glb();
  const std::size_t binAt = 20 + get32(whole, 12);
  const std::uint32_t binLength = get32(whole, binAt);
  std::vector<unsigned char> glb;
  for (const std::size_t cut : {std::size_t{1}, std::size_t{4}, std::size_t{8}, std::size_t{12}}) {
    SCOPED_TRACE(cut);
    glb = whole;
    glb.resize(glb.size() - cut);
    put32(glb, 8, static_cast<std::uint32_t>(glb.size()));
    expectGlbError(
        glb, {"chunk 1 (BIN)", "chunkLength " + std::to_string(binLength), "overruns the file"});
  }
  // A BIN chunk header itself cut off.
  glb.resize(binAt + 4);
  put32(glb, 8, static_cast<std::uint32_t>(glb.size()));
  expectGlbError(glb, {"chunk 1", "cut off"});
  // The BIN chunk declared shorter (consistently) than the buffer: the
  // buffer's byteLength is refused.
  glb = triangleBuilder().glb();
  put32(glb, binAt, binLength - 4);
  glb.resize(glb.size() - 4);
  put32(glb, 8, static_cast<std::uint32_t>(glb.size()));
  expectGlbError(glb, {"byteLength"});
}

TEST(SceneHostile, GlbChunkLengthOverflowIsAnError) {
  std::vector<unsigned char> glb = triangleBuilder().glb();
  put32(glb, 12, 0xFFFFFFFFu);  // 20 + length wraps in 32 bits
  expectGlbError(glb, {"chunk 0 (JSON)", "chunkLength 4294967295"});
  glb = triangleBuilder().glb();
  put32(glb, 20 + get32(glb, 12), 0xFFFFFFFFu);
  expectGlbError(glb, {"chunk 1 (BIN)", "chunkLength 4294967295"});
  glb = triangleBuilder().glb();
  put32(glb, 20 + get32(glb, 12), 0xFFFFFFF0u);  // a multiple of 4 that still overflows
  expectGlbError(glb, {"chunk 1 (BIN)", "chunkLength 4294967280"});
}

TEST(SceneHostile, GlbJsonChunkLongerThanTheFileIsAnError) {
  std::vector<unsigned char> glb = triangleBuilder().glb();
  put32(glb, 12, static_cast<std::uint32_t>(glb.size()));
  expectGlbError(
      glb, {"chunk 0 (JSON)", "chunkLength " + std::to_string(glb.size()), "overruns the file"});
}

TEST(SceneHostile, GlbTotalLengthDisagreeingWithTheFileIsAnError) {
  std::vector<unsigned char> glb = triangleBuilder().glb();
  const auto size = std::to_string(glb.size());
  put32(glb, 8, static_cast<std::uint32_t>(glb.size() + 4));
  expectGlbError(glb, {"length " + std::to_string(glb.size() + 4), size});
  put32(glb, 8, static_cast<std::uint32_t>(glb.size() - 4));
  expectGlbError(glb, {"length " + std::to_string(glb.size() - 4), size});
  // Trailing bytes after a consistent header are refused the same way.
  glb = triangleBuilder().glb();
  glb.insert(glb.end(), 16, 0);
  expectGlbError(glb, {"disagrees with the file size " + std::to_string(glb.size())});
}

// The spec asks for 4-byte aligned chunks; an unaligned JSON chunk (the BIN
// chunk right after it, unaligned) is tolerated like tinygltf does, and its
// data reads correctly. An unaligned BIN chunk length is refused.
TEST(SceneHostile, GlbUnalignedChunks) {
  const GltfBuilder b = triangleBuilder();
  json doc = b.doc();
  doc["buffers"] = {{{"byteLength", b.bytes().size()}}};
  std::string text = doc.dump();
  if (text.size() % 4 == 0) text += ' ';
  std::vector<unsigned char> glb = glbFile(text, b.bytes(), false);
  const std::size_t binAt = 20 + text.size();
  const std::size_t binLength = get32(glb, binAt);
  const auto file = writeBytes(locshade::testing::tempDir() / "model.glb", glb);
  const Scene scene = load(file);
  EXPECT_EQ(scene.primitive(scene.instances.at(0)).positions.at(1), glm::vec3(1, 0, 0));
  // A BIN chunk length of 2 more bytes (not a multiple of 4).
  glb.insert(glb.end(), 2, 0);
  put32(glb, binAt, static_cast<std::uint32_t>(binLength + 2));
  put32(glb, 8, static_cast<std::uint32_t>(glb.size()));
  expectGlbError(glb, {"chunk 1 (BIN): chunkLength " + std::to_string(binLength + 2) +
                       " is not a multiple of 4"});
}

TEST(SceneHostile, GlbWrongMagicOrVersionIsAnError) {
  std::vector<unsigned char> glb = triangleBuilder().glb();
  glb[3] = 'X';  // "glTX": not GLB, so read as JSON text, which it is not
  expectGlbError(glb, {"parse error"});
  glb = triangleBuilder().glb();
  put32(glb, 4, 1);  // glTF 1.0's binary container
  expectGlbError(glb, {"GLB", "version 1", "not 2"});
  put32(glb, 4, 3);
  expectGlbError(glb, {"version 3"});
}

TEST(SceneHostile, GlbWithoutJsonChunkTypeIsAnError) {
  std::vector<unsigned char> glb = triangleBuilder().glb();
  put32(glb, 16, 0x004E4942);  // BIN where JSON must be
  expectGlbError(glb, {"chunk 0", "not JSON"});
  glb = triangleBuilder().glb();
  put32(glb, 12, 0);  // an empty JSON chunk
  expectGlbError(glb, {"chunk 0 (JSON)", "empty"});
}

// ---- directories as URIs --------------------------------------------------------

TEST(SceneHostile, DirectoryAsBufferUriIsRefused) {
  for (const char* uri : {"sub", "sub/", "sub/.", "sub/..", "./"}) {
    SCOPED_TRACE(uri);
    const auto dir = locshade::testing::tempDir();
    fs::create_directories(dir / "sub");
    expectError(writeText(dir / "model.gltf", triangleBuilder().gltf(uri).dump()),
                {"refused", "is not a regular file"});
  }
}

// A triangle with UVs whose material's base colour texture is image 0 (`image`).
json textured(const json& image) {
  GltfBuilder b = triangleBuilder();
  b.addAccessor(std::vector<float>{0, 0, 1, 0, 0, 1}, kFloat, "VEC2", 3);
  b.doc()["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 2;
  b.doc()["meshes"][0]["primitives"][0]["material"] = 0;
  b.doc()["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  b.doc()["textures"] = {{{"source", 0}}};
  b.doc()["images"] = {image};
  return b.gltf();
}

TEST(SceneHostile, DirectoryAsImageUriIsRefused) {
  for (const char* uri : {".", "sub", "sub/", "sub/.."}) {
    SCOPED_TRACE(uri);
    const auto dir = locshade::testing::tempDir();
    fs::create_directories(dir / "sub");
    writeBytes(dir / "sub" / "real.bmp", tinyBmp());
    expectError(writeText(dir / "model.gltf", textured({{"uri", uri}}).dump()),
                {"images[0].uri", "could not be read", "is not a regular file"});
  }
  // The same folder with a real image in it loads.
  const auto dir = locshade::testing::tempDir();
  fs::create_directories(dir / "sub");
  writeBytes(dir / "sub" / "real.bmp", tinyBmp());
  EXPECT_NO_THROW(load(writeText(dir / "model.gltf", textured({{"uri", "sub/real.bmp"}}).dump())));
}

// ---- huge data: URIs ---------------------------------------------------------------

// 4 MiB of base64 (3 MiB decoded) for a buffer whose byteLength says 42: the
// size mismatch is an error, and the message does not repeat the megabytes.
TEST(SceneHostile, HugeDataUriWithTinyByteLengthIsAnError) {
  const GltfBuilder b = triangleBuilder();
  json doc = b.gltf();
  std::vector<unsigned char> payload(3 << 20, 0x5a);
  std::memcpy(payload.data(), b.bytes().data(), b.bytes().size());
  const std::string uri = "data:application/octet-stream;base64," + base64(payload);
  doc["buffers"][0]["uri"] = uri;
  const auto file = writeText(locshade::testing::tempDir() / "model.gltf", doc.dump());
  const std::string message = loadError(file);
  EXPECT_NE(message.find("model.gltf"), std::string::npos) << message.substr(0, 300);
  EXPECT_NE(message.find("Failed to decode 'uri'"), std::string::npos) << message.substr(0, 300);
  EXPECT_NE(message.find(std::to_string(uri.size()) + " characters"), std::string::npos)
      << message.substr(0, 300);
  EXPECT_LT(message.size(), 1000u) << message.substr(0, 300);
}

// The GLB path of the same: a data: URI buffer beside the BIN chunk.
TEST(SceneHostile, HugeDataUriInGlbIsAnError) {
  const GltfBuilder b = triangleBuilder();
  const std::vector<unsigned char> payload(1 << 20, 0x11);
  json doc = b.doc();
  doc["buffers"] = {
      {{"byteLength", b.bytes().size()}},
      {{"byteLength", 16}, {"uri", "data:application/octet-stream;base64," + base64(payload)}}};
  const std::vector<unsigned char> out = glbFile(doc.dump(), b.bytes());
  const auto file = writeBytes(locshade::testing::tempDir() / "model.glb", out);
  const std::string message = loadError(file);
  EXPECT_NE(message.find("Failed to decode 'uri'"), std::string::npos) << message.substr(0, 300);
  EXPECT_LT(message.size(), 1000u) << message.substr(0, 300);
}

// A data: URI longer than kMaxJsonStringBytes is refused by the shape check
// before tinygltf parses (and copies, and decodes) it. The bytes are an
// anonymous mapping that is never written past its first page, so the test
// itself stays small: the pages read as the shared zero page.
TEST(SceneHostile, DataUriOverTheCapIsRefusedBeforeParsing) {
  const std::size_t size = locshade::scene::kMaxJsonStringBytes + (std::size_t{1} << 20);
  static_assert(locshade::scene::kMaxJsonStringBytes + (1 << 20) <= locshade::scene::kMaxFileBytes);
  void* map = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(map, MAP_FAILED);
  auto* bytes = static_cast<unsigned char*>(map);
  const std::string head =
      R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":4,"uri":"data:application/octet-stream;base64,)";
  std::memcpy(bytes, head.data(), head.size());
  std::string message;
  try {
    locshade::scene::loadFromMemory(std::span<const unsigned char>(bytes, size), "huge.gltf");
  } catch (const Error& e) {
    message = e.what();
  }
  ::munmap(map, size);
  EXPECT_NE(message.find("huge.gltf"), std::string::npos) << message;
  EXPECT_NE(
      message.find("exceeds the cap of " + std::to_string(locshade::scene::kMaxJsonStringBytes)),
      std::string::npos)
      << message;
}

// An image data: URI whose header claims more pixels than kMaxImagePixels is
// refused from the header, before any pixel is decoded.
TEST(SceneHostile, ImageDataUriOverThePixelCapIsRefused) {
  // PNG signature and an IHDR of 10000 x 10000 RGBA8 (1e8 > 2^26 pixels).
  std::vector<unsigned char> png = {0x89, 'P',  'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a, 0,    0, 0,
                                    13,   'I',  'H', 'D', 'R',  0,    0,    0x27, 0x10, 0, 0,
                                    0x27, 0x10, 8,   6,   0,    0,    0,    0,    0,    0, 0};
  png.resize(png.size() + 64, 0);  // an IDAT stb never reaches
  expectGltfError(textured({{"uri", "data:image/png;base64," + base64(png)}}),
                  {"images[0]", "10000x10000 pixels exceed the cap of 67108864"});
  // Several megabytes of undecodable image data: a clear error.
  std::vector<unsigned char> garbage(4 << 20, 0x42);
  expectGltfError(textured({{"uri", "data:image/png;base64," + base64(garbage)}}),
                  {"images[0]", "cannot be decoded"});
}

// ---- non-finite floats ------------------------------------------------------------

TEST(SceneHostile, NonFiniteNormalIsAnError) {
  for (const float bad : {kNan, kInf, -kInf}) {
    SCOPED_TRACE(bad);
    GltfBuilder b = triangleBuilder();
    std::vector<float> normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    normals[5] = bad;
    const int n = b.addAccessor(normals, kFloat, "VEC3", 3);
    b.doc()["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = n;
    std::ostringstream value;
    value << double(bad);
    expectGltfError(b.gltf(), {"meshes[0].primitives[0].attributes.NORMAL: accessors[2]",
                               "value 5 is " + value.str() + ", not finite"});
  }
}

// Finite but huge normals overflow glm::length: the documented repair is the
// fallback normal (0, 0, 1), never a NaN.
TEST(SceneHostile, NormalOverflowingLengthFallsBack) {
  GltfBuilder b = triangleBuilder();
  const float big = std::numeric_limits<float>::max();
  const int n =
      b.addAccessor(std::vector<float>{big, big, big, 0, 0, 2, 0, 0, 1e-30f}, kFloat, "VEC3", 3);
  b.doc()["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = n;
  const Scene scene = load(writeText(locshade::testing::tempDir() / "model.gltf", b.gltf().dump()));
  const auto& normals = scene.primitive(scene.instances.at(0)).normals;
  EXPECT_EQ(normals.at(0), glm::vec3(0, 0, 1));
  EXPECT_EQ(normals.at(1), glm::vec3(0, 0, 1));
  for (const auto& normal : normals) {
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isfinite(normal[k]));
  }
}

// A skinned triangle (testing::skinnedBuilder) whose vertices all use
// joints 0 and 1 of the skin.
GltfBuilder skinned(const std::vector<float>& weights) {
  return skinnedBuilder({0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0}, weights);
}

TEST(SceneHostile, NonFiniteSkinWeightIsAnError) {
  for (const float bad : {kNan, kInf}) {
    SCOPED_TRACE(bad);
    std::vector<float> weights = {1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 1, 0, 0, 0};
    weights[5] = bad;
    std::ostringstream value;
    value << double(bad);
    expectGltfError(skinned(weights).gltf(),
                    {"meshes[0].primitives[0].attributes.WEIGHTS_0: accessors[3]",
                     "value 5 is " + value.str()});
  }
}

// Finite weights near FLT_MAX: their float sum overflows to inf, and w / inf
// would zero every weight (the vertex would collapse to the origin when
// skinned). The loader sums in double, so they renormalise to 0.5 / 0.5.
TEST(SceneHostile, SkinWeightsNearFloatMaxRenormaliseWithoutOverflow) {
  const float big = std::numeric_limits<float>::max();
  const Scene scene =
      load(writeText(locshade::testing::tempDir() / "model.gltf",
                     skinned({big, big, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}).gltf().dump()));
  const auto& weights = scene.primitive(scene.instances.at(0)).weights;
  EXPECT_EQ(weights.at(0), glm::vec4(0.5f, 0.5f, 0, 0));
  EXPECT_EQ(weights.at(1), glm::vec4(1, 0, 0, 0));
}

TEST(SceneHostile, NonFiniteInverseBindMatrixIsAnError) {
  GltfBuilder b = skinned({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0});
  std::vector<float> matrices(32, 0.0f);
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 4; ++k) matrices[static_cast<std::size_t>(16 * j + 5 * k)] = 1.0f;
  matrices[28] = kNan;
  const int ibm = b.addAccessor(matrices, kFloat, "MAT4", 2);
  b.doc()["skins"][0]["inverseBindMatrices"] = ibm;
  expectGltfError(b.gltf(), {"skins[0].inverseBindMatrices: accessors[4]", "value 28 is nan"});
}

// A morph target on the triangle (POSITION deltas accessor 2, NORMAL 3).
GltfBuilder morphed(const std::vector<float>& positionDeltas,
                    const std::vector<float>& normalDeltas) {
  GltfBuilder b = triangleBuilder();
  const int p = b.addAccessor(positionDeltas, kFloat, "VEC3", 3);
  const int n = b.addAccessor(normalDeltas, kFloat, "VEC3", 3);
  b.doc()["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", p}, {"NORMAL", n}}};
  b.doc()["meshes"][0]["weights"] = {0.5};
  return b;
}

TEST(SceneHostile, NonFiniteMorphDeltaIsAnError) {
  const std::vector<float> zeros(9, 0.0f);
  std::vector<float> bad = zeros;
  bad[7] = kNan;
  expectGltfError(morphed(bad, zeros).gltf(),
                  {"meshes[0].primitives[0].targets[0].POSITION: accessors[2]", "value 7 is nan"});
  bad[7] = -kInf;
  expectGltfError(morphed(zeros, bad).gltf(),
                  {"meshes[0].primitives[0].targets[0].NORMAL: accessors[3]", "value 7 is -inf"});
}

// A NaN brought in by a sparse substitution over finite dense values.
TEST(SceneHostile, NonFiniteSparseValueIsAnError) {
  GltfBuilder b = triangleBuilder();
  const int indices = b.addAccessor(std::vector<std::uint16_t>{2, 0}, kUShort, "SCALAR", 2);
  const int values = b.addAccessor(std::vector<float>{1, kNan, 1}, kFloat, "VEC3", 1);
  json doc = b.gltf();
  doc["accessors"][0]["sparse"] = {
      {"count", 1},
      {"indices",
       {{"bufferView", doc["accessors"][static_cast<std::size_t>(indices)]["bufferView"]},
        {"componentType", kUShort}}},
      {"values",
       {{"bufferView", doc["accessors"][static_cast<std::size_t>(values)]["bufferView"]}}}};
  expectGltfError(doc, {"attributes.POSITION: accessors[0]", "value 7 is nan"});
}

// A translation animation of node 0: input accessor 2, output accessor 3.
json animated(const std::vector<float>& times, const std::vector<float>& values) {
  GltfBuilder b = triangleBuilder();
  b.addTranslationAnimation(times, values);
  return b.gltf();
}

TEST(SceneHostile, NonFiniteKeyframeTimeIsAnError) {
  const std::vector<float> values(9, 1.0f);
  expectGltfError(animated({0.0f, kNan, 2.0f}, values),
                  {"animations[0].samplers[0].input: accessors[2]", "value 1 is nan, not finite"});
  expectGltfError(animated({0.0f, 1.0f, kInf}, values),
                  {"animations[0].samplers[0].input: accessors[2]", "value 2 is inf, not finite"});
  expectGltfError(animated({-kInf, 1.0f, 2.0f}, values),
                  {"animations[0].samplers[0].input: accessors[2]", "value 0 is -inf"});
}

TEST(SceneHostile, NonFiniteKeyframeValueIsAnError) {
  std::vector<float> values(9, 1.0f);
  values[4] = kNan;
  expectGltfError(animated({0.0f, 1.0f, 2.0f}, values),
                  {"animations[0].samplers[0].output: accessors[3]", "value 4 is nan"});
  values[4] = kInf;
  expectGltfError(animated({0.0f, 1.0f, 2.0f}, values),
                  {"animations[0].samplers[0].output: accessors[3]", "value 4 is inf"});
}

// Morph weights animated through a weights channel: a NaN weight key.
TEST(SceneHostile, NonFiniteMorphWeightKeyIsAnError) {
  const std::vector<float> zeros(9, 0.0f);
  GltfBuilder b = morphed(zeros, zeros);
  const int input = b.addAccessor(std::vector<float>{0.0f, 1.0f}, kFloat, "SCALAR", 2);
  const int output = b.addAccessor(std::vector<float>{0.0f, kNan}, kFloat, "SCALAR", 2);
  b.doc()["animations"] = {
      {{"samplers", {{{"input", input}, {"output", output}}}},
       {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}}}}};
  expectGltfError(b.gltf(), {"animations[0].samplers[0].output: accessors[5]", "value 1 is nan"});
}

// Loader bug fixed with this test (LoadContext::requireFinite): JSON numbers
// finite as doubles but beyond FLT_MAX (1e39) loaded as inf once stored as
// floats: node transforms, base colour factors, morph weights.
TEST(SceneHostile, JsonNumbersBeyondTheFloatRangeAreAnError) {
  json doc = triangleBuilder().gltf();
  doc["nodes"][0]["translation"] = {0.0, 1e39, 0.0};
  expectGltfError(doc, {"nodes[0].translation", "value 1 is 1e+39, beyond the 32-bit float range"});
  doc = triangleBuilder().gltf();
  doc["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -4e38, 0, 0, 1};
  expectGltfError(doc, {"nodes[0].matrix", "value 12 is -4e+38"});
  doc = triangleBuilder().gltf();
  doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorFactor", {1.0, 1.0, 3.5e38, 1.0}}}}}};
  expectGltfError(doc, {"materials[0].pbrMetallicRoughness.baseColorFactor", "value 2 is 3.5e+38"});
  const std::vector<float> zeros(9, 0.0f);
  doc = morphed(zeros, zeros).gltf();
  doc["meshes"][0]["weights"] = {1e300};
  expectGltfError(doc, {"meshes[0].weights", "value 0 is 1e+300"});
  // FLT_MAX itself is a float.
  doc = triangleBuilder().gltf();
  doc["nodes"][0]["translation"] = {0.0, double(std::numeric_limits<float>::max()), 0.0};
  const Scene scene = load(writeText(locshade::testing::tempDir() / "model.gltf", doc.dump()));
  EXPECT_EQ(scene.nodes.at(0).translation.y, std::numeric_limits<float>::max());
}

// ---- Memory declared by a small file (the second round) ------------------------

// Peak resident memory of this process so far, in MiB (each CTest test runs
// alone in its process: gtest_discover_tests).
long peakMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024;
}

using locshade::testing::zeroPositions;

// What the file declares reaches LoadOptions::beforeDecoding before any
// accessor is decoded, so a budget refuses it in a few megabytes (the file
// took 6.0 GB for 17 s before: the caps counted decoded values only).
TEST(SceneHostile, DeclaredSizesArriveBeforeAnythingIsDecoded) {
  const json doc = zeroPositions(44'739'240);  // 3 x 44739240 values: just under the cap
  const std::string text = doc.dump();
  EXPECT_LT(text.size(), 1000u);
  const auto file = writeText(locshade::testing::tempDir() / "zeros.gltf", text);
  locshade::scene::LoadOptions options;
  locshade::scene::DeclaredScene seen;
  options.beforeDecoding = [&](const locshade::scene::DeclaredScene& d) {
    seen = d;
    throw Error("refused by the test");
  };
  const long before = peakMiB();
  EXPECT_THROW(load(file, options), Error);
  ASSERT_EQ(seen.primitives.size(), 1u);
  EXPECT_EQ(seen.primitives[0].vertices, 44'739'240u);
  EXPECT_EQ(seen.primitives[0].indices, 44'739'240u);
  EXPECT_EQ(seen.primitives[0].instances, 1u);
  EXPECT_EQ(seen.primitives[0].position,
            "meshes[0].primitives[0].attributes.POSITION (accessors[0])");
  // The Scene's arrays alone are over 2 GB; nothing was decoded.
  EXPECT_GT(locshade::scene::decodedBytes(seen), std::uint64_t{2} << 30);
  EXPECT_LT(peakMiB() - before, 64) << "MiB of peak resident memory while refusing";
}

// A count that is not a multiple of 3 reached 1.76 GB before it was refused:
// now it is refused from the JSON, before anything is decoded.
TEST(SceneHostile, PartialTriangleIsRefusedBeforeDecoding) {
  const long before = peakMiB();
  expectGltfError(zeroPositions(44'739'241),
                  {"meshes[0].primitives[0].attributes.POSITION (accessors[0])",
                   "count 44739241: a non-indexed triangle list needs a multiple of 3 vertices "
                   "(a trailing partial triangle)"});
  EXPECT_LT(peakMiB() - before, 64) << "MiB of peak resident memory while refusing";
  json indexed = triangleBuilder().gltf();
  indexed["accessors"][1]["count"] = 2;
  expectGltfError(indexed, {"meshes[0].primitives[0].indices",
                            "count 2 does not make whole triangles (a trailing partial triangle)"});
}

// ---- Terminal-safe messages ----------------------------------------------------

TEST(SceneHostile, NamesInMessagesAreQuotedEscapedAndCut) {
  json doc = triangleBuilder().gltf();
  doc["extensionsRequired"] = {"\x1b]0;owned\x07\x1b[2J" + std::string(100'000, 'x')};
  const std::string message =
      loadError(writeText(locshade::testing::tempDir() / "model.gltf", doc.dump()));
  EXPECT_NE(message.find(R"(extensionsRequired: "\x1b]0;owned\x07\x1b[2Jxx)"), std::string::npos)
      << message.substr(0, 400);
  EXPECT_NE(message.find("...\" (100014 characters) is not supported"), std::string::npos)
      << message.substr(0, 400);
  EXPECT_EQ(message.find('\x1b'), std::string::npos);
  EXPECT_LT(message.size(), 400u);
}

// Each within the float range, their product (the shader's and the export's
// light colour) is not: refused where it enters.
TEST(SceneHostile, LightColourTimesIntensityBeyondTheFloatRangeIsRefused) {
  json doc = triangleBuilder().gltf();
  doc["extensionsUsed"] = {"KHR_lights_punctual"};
  doc["extensions"] = {
      {"KHR_lights_punctual",
       {{"lights",
         {{{"type", "directional"}, {"color", {1.0, 2e20, 1.0}}, {"intensity", 1e20}}}}}}};
  doc["nodes"][0]["extensions"] = {{"KHR_lights_punctual", {{"light", 0}}}};
  expectGltfError(doc, {"KHR_lights_punctual.lights[0]",
                        "color[1] x intensity = 2e+40 is beyond the 32-bit float range"});
}

// ---- glTF conformance ------------------------------------------------------------

// A PNG header of 30000 x 30000: stb_image refuses to read its header at all
// ("unknown image type"), which hid that the pixel cap refuses it.
TEST(SceneHostile, HugePngHeaderIsRefusedByThePixelCap) {
  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n',
                                    0,    0,   0,   13,  'I',  'H',  'D',  'R'};
  for (std::uint32_t v : {30000u, 30000u})
    for (int shift = 24; shift >= 0; shift -= 8) png.push_back((v >> shift) & 0xFF);
  png.insert(png.end(), {8, 6, 0, 0, 0, 0, 0, 0, 0});  // RGBA8, a CRC of zeros
  GltfBuilder b = triangleBuilder();
  const int view = b.addView(png.data(), png.size());
  b.doc()["images"] = {{{"bufferView", view}, {"mimeType", "image/png"}}};
  expectGltfError(b.gltf(), {"images[0]", "30000x30000 pixels exceed the cap of 67108864"});
}

// The spec: clients must ignore chunks of unknown types.
TEST(SceneHostile, GlbUnknownChunksAreIgnored) {
  const auto withChunk = [](std::vector<unsigned char> glb, std::uint32_t type, std::size_t at) {
    std::vector<unsigned char> chunk(16, 0);
    put32(chunk, 0, 8);
    put32(chunk, 4, type);
    glb.insert(glb.begin() + static_cast<std::ptrdiff_t>(at), chunk.begin(), chunk.end());
    put32(glb, 8, static_cast<std::uint32_t>(glb.size()));
    return glb;
  };
  const std::vector<unsigned char> glb = triangleBuilder().glb();
  const auto afterBin = withChunk(glb, 0x12345678, glb.size());
  const Scene scene = load(writeBytes(locshade::testing::tempDir() / "model.glb", afterBin));
  EXPECT_EQ(scene.primitive(scene.instances.at(0)).positions.size(), 3u);
  // Before BIN: the JSON chunk is chunk 0; chunk 1 is then unknown, BIN chunk 2.
  const std::size_t afterJson = 20 + get32(glb, 12);
  expectGlbError(withChunk(glb, 0x12345678, afterJson),
                 {"GLB chunk 2 (BIN)", "the BIN chunk must be chunk 1"});
  // Two BIN chunks are refused, as the spec allows one.
  expectGlbError(withChunk(glb, 0x004E4942, glb.size()),
                 {"GLB chunk 2 (BIN)", "a second BIN chunk (a GLB has at most one, chunk 1)"});
  // A JSON-only GLB followed by an unknown chunk loads too (no buffer).
  json doc = triangleBuilder().gltf();
  std::string text = doc.dump();
  auto jsonOnly = withChunk(glbFile(text, {}), 0x0badc0de, glbFile(text, {}).size());
  const Scene again = load(writeBytes(locshade::testing::tempDir() / "model.glb", jsonOnly));
  EXPECT_EQ(again.instances.size(), 1u);
}

TEST(SceneHostile, MisalignedAccessorsAndZeroStridesAreRefused) {
  // A FLOAT accessor 2 bytes into its view.
  json doc = triangleBuilder({0, 0, 0, 1, 0, 0, 0, 1, 0, 0}).gltf();
  doc["accessors"][0]["byteOffset"] = 2;
  doc["accessors"][0]["count"] = 3;
  expectGltfError(doc, {"attributes.POSITION: accessors[0]",
                        "byteOffset 2 (bufferView 0 at byte 0) is not a multiple of the "
                        "component size 4"});
  // A view starting 2 bytes into the buffer: the sum is what is aligned.
  doc = triangleBuilder().gltf();
  doc["bufferViews"][0]["byteOffset"] = 2;
  doc["bufferViews"][0]["byteLength"] = 34;
  expectGltfError(doc, {"accessors[0]", "(bufferView 0 at byte 2) is not a multiple"});
  // "byteStride": 0 (the spec: 4 .. 252) reads as absent in tinygltf.
  doc = triangleBuilder().gltf();
  doc["bufferViews"][0]["byteStride"] = 0;
  expectGltfError(doc, {"bufferViews[0].byteStride: 0 is not a stride"});
  // A byteStride of 0 elsewhere (in extras) is not a stride and loads.
  doc = triangleBuilder().gltf();
  doc["extras"] = {{"bufferViews", {{{"byteStride", 0}}}}};
  doc["bufferViews"][1]["extras"] = {{"byteStride", 0}};
  EXPECT_EQ(loadError(writeText(locshade::testing::tempDir() / "model.gltf", doc.dump())), "");
}

// glTF 2.0 has no 32-bit signed INT (5124): its element size is unknown, so
// it is refused before the size is used (the fuzzer found a division by zero
// in the range check of an index accessor of that type).
TEST(SceneHostile, UnknownComponentTypeIsRefusedBeforeItsSizeIsUsed) {
  json doc = triangleBuilder().gltf();
  doc["accessors"][1]["componentType"] = 5124;
  expectGltfError(doc, {"accessors[1]", "componentType 5124 is not a glTF component type"});
}

}  // namespace
