// The MToon bake (bake/uv_bake.h, bake/mtoon.h, docs/mtoon.md):
// the UV raster, resolve and dilation passes against fp64 twins, the 8-bit
// quantisation, and the bake end to end through locshade-replay's engine:
// the texture gives back the offsets at the vertices, what cannot be baked
// is refused with nothing written, and a VRM 1.0 input keeps its VRM data.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <stb/stb_image.h>
#include <unistd.h>

#include "bake/mtoon.h"
#include "bake/uv_bake.h"
#include "error.h"
#include "gpu/buffer.h"
#include "io/atomic_file.h"
#include "io/glb.h"
#include "replay/import.h"
#include "replay/replay.h"
#include "scene/load.h"
#include "testing/assets.h"
#include "testing/gpu.h"

namespace locshade::bake {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class Bake : public testing::GpuTest {};

// A fresh folder unique to this process (CTest runs the binary once per
// validation mode, at the same time).
fs::path freshDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::temp_directory_path() / ("locshade-bake-" + std::to_string(::getpid())) / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The JSON and BIN chunks of a .glb.
struct Glb {
  json gltf;
  std::vector<unsigned char> bin;
};

Glb readGlb(const fs::path& path) {
  const std::string bytes = testing::readFile(path);
  Glb out;
  if (bytes.size() < 20) return out;
  std::uint32_t jsonLength = 0;
  std::memcpy(&jsonLength, bytes.data() + 12, 4);
  out.gltf = json::parse(bytes.begin() + 20, bytes.begin() + 20 + jsonLength);
  const std::size_t binAt = 20 + jsonLength;
  if (bytes.size() >= binAt + 8) {
    std::uint32_t binLength = 0;
    std::memcpy(&binLength, bytes.data() + binAt, 4);
    out.bin.assign(bytes.begin() + static_cast<std::ptrdiff_t>(binAt + 8),
                   bytes.begin() + static_cast<std::ptrdiff_t>(binAt + 8 + binLength));
  }
  return out;
}

// The bytes of bufferView `view` of a .glb.
std::vector<unsigned char> viewBytes(const Glb& glb, std::size_t view) {
  const json& v = glb.gltf.at("bufferViews").at(view);
  const std::size_t at = v.value("byteOffset", std::size_t{0});
  return {
      glb.bin.begin() + static_cast<std::ptrdiff_t>(at),
      glb.bin.begin() + static_cast<std::ptrdiff_t>(at + v.at("byteLength").get<std::size_t>())};
}

gpu::Buffer floats(gpu::Context& context, const std::vector<float>& values) {
  gpu::Buffer b(context, values.size() * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                "test keys");
  b.write(std::span<const float>(values));
  return b;
}

// Barycentric coordinates of p in triangle (a, b, c), in fp64.
std::array<double, 3> barycentric(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  const double d = (b.y - c.y) * (a.x - c.x) + (c.x - b.x) * (a.y - c.y);
  const double l0 = ((b.y - c.y) * (p.x - c.x) + (c.x - b.x) * (p.y - c.y)) / d;
  const double l1 = ((c.y - a.y) * (p.x - c.x) + (a.x - c.x) * (p.y - c.y)) / d;
  return {l0, l1, 1.0 - l0 - l1};
}

// Two triangles apart in UV space (the line u + v = 1.1 between them), six
// vertices, offsets in column 1 of 2 (column 0 holds 9, which a wrong column
// would read) of two keyframes mixed at t = 0.25.
struct TwoTriangles {
  std::vector<glm::vec2> uvs{{0.1f, 0.1f},  {0.9f, 0.2f},   {0.3f, 0.8f},
                             {0.95f, 0.5f}, {0.55f, 0.85f}, {0.95f, 0.95f}};
  std::vector<std::uint32_t> indices{0, 1, 2, 3, 4, 5};
  std::vector<float> a{9, -0.3f, 9, 0.8f, 9, 0.1f, 9, -0.6f, 9, 0.45f, 9, 0.7f};
  std::vector<float> b{9, 0.5f, 9, 0.2f, 9, -0.1f, 9, 0.3f, 9, 0.05f, 9, -0.2f};
  float t = 0.25f;
  double offset(std::uint32_t v) const {
    return static_cast<double>(a[2 * v + 1]) +
           static_cast<double>(t) * (static_cast<double>(b[2 * v + 1]) - a[2 * v + 1]);
  }
};

// The fp64 twin of the raster and resolve passes at one texel centre:
// whether it lies inside a triangle with every barycentric coordinate at
// least `margin` (away from edges, where raster rules decide), outside every
// triangle by `margin`, or neither; and the interpolated offset inside.
struct TexelTruth {
  enum class Where { Inside, Outside, Edge } where = Where::Edge;
  double value = 0.0;
};

TexelTruth truthAt(const TwoTriangles& mesh, std::uint32_t x, std::uint32_t y, std::uint32_t size,
                   double margin) {
  const glm::dvec2 p{(x + 0.5) / size, (y + 0.5) / size};
  bool outside = true;
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    const std::uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
    const auto l = barycentric(p, mesh.uvs[i0], mesh.uvs[i1], mesh.uvs[i2]);
    const double lowest = std::min({l[0], l[1], l[2]});
    if (lowest >= margin)
      return {TexelTruth::Where::Inside,
              l[0] * mesh.offset(i0) + l[1] * mesh.offset(i1) + l[2] * mesh.offset(i2)};
    if (lowest > -margin) outside = false;
  }
  return {outside ? TexelTruth::Where::Outside : TexelTruth::Where::Edge, 0.0};
}

UvTexture bakeTwoTriangles(gpu::Context& context, const TwoTriangles& mesh, std::uint32_t size,
                           std::uint32_t dilation) {
  gpu::Buffer a = floats(context, mesh.a), b = floats(context, mesh.b);
  UvDraw draw;
  draw.uvs = mesh.uvs;
  draw.indices = mesh.indices;
  draw.keyA = &a;
  draw.keyB = &b;
  draw.weight = mesh.t;
  draw.columns = 2;
  draw.column = 1;
  UvBakeOptions options;
  options.size = size;
  options.dilation = dilation;
  return bakeUv(context, std::span(&draw, 1), options);
}

// Texels inside a triangle hold the fp64 barycentric interpolation of the
// vertices' mixed offsets; texels outside hold the uncovered value.
TEST_F(Bake, RasterInterpolatesOffsetsAsTheFp64Twin) {
  const TwoTriangles mesh;
  constexpr std::uint32_t kSize = 64;
  const UvTexture tex = bakeTwoTriangles(context(), mesh, kSize, 0);
  ASSERT_EQ(tex.texels.size(), kSize * kSize);
  // fp32 attribute interpolation of values of magnitude <= 1: a few ulp of
  // 1 (1.2e-7) per barycentric product; 1e-5 leaves room and still fails
  // any texel that reads a wrong vertex, column or keyframe weight.
  constexpr double kTolerance = 1e-5;
  // Texel centres within 1/8 texel of an edge are left to raster rules.
  const double margin = 0.125 / kSize;
  int inside = 0, outside = 0;
  double worst = 0.0;
  float lo = 1e30f, hi = -1e30f;
  for (std::uint32_t y = 0; y < kSize; ++y) {
    for (std::uint32_t x = 0; x < kSize; ++x) {
      const float texel = tex.texels[y * kSize + x];
      if (!isUncovered(texel)) {
        lo = std::min(lo, texel);
        hi = std::max(hi, texel);
      }
      const TexelTruth truth = truthAt(mesh, x, y, kSize, margin);
      if (truth.where == TexelTruth::Where::Inside) {
        ++inside;
        ASSERT_FALSE(isUncovered(texel)) << "texel " << x << ", " << y;
        worst = std::max(worst, std::abs(texel - truth.value));
      } else if (truth.where == TexelTruth::Where::Outside) {
        ++outside;
        EXPECT_TRUE(isUncovered(texel)) << "texel " << x << ", " << y << " holds " << texel;
      }
    }
  }
  EXPECT_LE(worst, kTolerance);
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 1000);
  EXPECT_EQ(tex.lo, lo);
  EXPECT_EQ(tex.hi, hi);
  EXPECT_EQ(tex.conflicts, 0u);
  EXPECT_GE(tex.covered, static_cast<std::uint64_t>(inside));
  EXPECT_LE(tex.covered, kSize * kSize - static_cast<std::uint64_t>(outside));
}

// The fp64 twin of bake_dilate.comp: an uncovered texel takes the mean of
// its covered 8-neighbours.
std::vector<double> dilateTwin(const std::vector<double>& in, std::uint32_t size,
                               const std::vector<bool>& coveredIn, std::vector<bool>& coveredOut) {
  std::vector<double> out(in);
  coveredOut = coveredIn;
  for (std::uint32_t y = 0; y < size; ++y) {
    for (std::uint32_t x = 0; x < size; ++x) {
      const std::size_t i = std::size_t{y} * size + x;
      if (coveredIn[i]) continue;
      double sum = 0.0;
      int n = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = static_cast<int>(x) + dx, ny = static_cast<int>(y) + dy;
          if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= static_cast<int>(size) ||
              ny >= static_cast<int>(size))
            continue;
          const std::size_t j = static_cast<std::size_t>(ny) * size + static_cast<std::size_t>(nx);
          if (!coveredIn[j]) continue;
          sum += in[j];
          ++n;
        }
      }
      if (n > 0) {
        out[i] = sum / n;
        coveredOut[i] = true;
      }
    }
  }
  return out;
}

TEST_F(Bake, DilationGrowsIslandsAsTheFp64Twin) {
  const TwoTriangles mesh;
  constexpr std::uint32_t kSize = 48;
  constexpr std::uint32_t kPasses = 3;
  const UvTexture raw = bakeTwoTriangles(context(), mesh, kSize, 0);
  const UvTexture grown = bakeTwoTriangles(context(), mesh, kSize, kPasses);
  std::vector<double> values(raw.texels.begin(), raw.texels.end());
  std::vector<bool> covered(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) covered[i] = !isUncovered(raw.texels[i]);
  for (std::uint32_t pass = 0; pass < kPasses; ++pass) {
    std::vector<bool> next;
    values = dilateTwin(values, kSize, covered, next);
    covered = next;
  }
  // fp32 sums of up to 8 values <= 1 and a division, three passes deep.
  constexpr double kTolerance = 1e-6;
  int grownTexels = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    ASSERT_EQ(!isUncovered(grown.texels[i]), covered[i]) << "texel " << i;
    if (!covered[i]) continue;
    EXPECT_NEAR(grown.texels[i], values[i], kTolerance) << "texel " << i;
    grownTexels += isUncovered(raw.texels[i]) ? 1 : 0;
  }
  EXPECT_GT(grownTexels, 100);
  // Dilation does not change what was covered nor the range.
  EXPECT_EQ(grown.covered, raw.covered);
  EXPECT_EQ(grown.lo, raw.lo);
  EXPECT_EQ(grown.hi, raw.hi);
}

// Two triangles on the same UVs: offsets that differ are a conflict at the
// texels they share, equal offsets are not.
TEST_F(Bake, OverlappingUvsWithDifferentOffsetsConflict) {
  const std::vector<glm::vec2> uvs{{0.2f, 0.2f}, {0.8f, 0.2f}, {0.5f, 0.8f},
                                   {0.2f, 0.2f}, {0.8f, 0.2f}, {0.5f, 0.8f}};
  const std::vector<std::uint32_t> indices{0, 1, 2, 3, 4, 5};
  for (const float second : {0.5f, 0.2f}) {
    gpu::Buffer keys = floats(context(), {0.5f, 0.5f, 0.5f, second, second, second});
    UvDraw draw;
    draw.uvs = uvs;
    draw.indices = indices;
    draw.keyA = &keys;
    UvBakeOptions options;
    options.size = 32;
    const UvTexture tex = bakeUv(context(), std::span(&draw, 1), options);
    if (second == 0.5f) {
      EXPECT_EQ(tex.conflicts, 0u);
    } else {
      EXPECT_GT(tex.conflicts, 50u);
      EXPECT_EQ(tex.conflicts, tex.covered);
      EXPECT_LT(tex.firstConflict, 32u * 32u);
      // Where they conflict the texture holds the mean of the two.
      EXPECT_FLOAT_EQ(tex.texels[tex.firstConflict], 0.35f);
      EXPECT_FLOAT_EQ(tex.lo, 0.2f);
      EXPECT_FLOAT_EQ(tex.hi, 0.5f);
    }
  }
}

// The 8-bit quantisation: offset 0 is a level exactly; every offset of the
// range comes back within half a step (linear); sRGB-encoded levels are
// finer near 0 and coarser near 1, within half their widest gap.
TEST(BakeQuantise, ZeroIsExactAndErrorsAreWithinHalfAStep) {
  const double lo = -0.37, hi = 1.31;
  const double step = (hi - lo) / 254.0;
  const double base = -std::ceil(-lo / step) * step;
  EXPECT_LE(base, lo);
  EXPECT_GE(base + 255.0 * step, hi);
  EXPECT_NEAR(dequantise(quantise(0.0, base, step, TextureEncoding::Linear), base, step,
                         TextureEncoding::Linear),
              0.0, 1e-12);
  double worstLinear = 0.0, worstSrgb = 0.0;
  for (int i = 0; i <= 1000; ++i) {
    const double o = lo + (hi - lo) * i / 1000.0;
    worstLinear =
        std::max(worstLinear, std::abs(dequantise(quantise(o, base, step, TextureEncoding::Linear),
                                                  base, step, TextureEncoding::Linear) -
                                       o));
    worstSrgb =
        std::max(worstSrgb, std::abs(dequantise(quantise(o, base, step, TextureEncoding::Srgb),
                                                base, step, TextureEncoding::Srgb) -
                                     o));
  }
  EXPECT_LE(worstLinear, step / 2 + 1e-12);
  // The widest sRGB level is the last: 1 - decode(254 / 255) = 0.00890 of
  // the range's 255 steps.
  EXPECT_LE(worstSrgb, 0.5 * 0.00890 * 255.0 * step + 1e-12);
  EXPECT_GT(worstSrgb, worstLinear);
  // Levels clamp: nothing outside 0..255.
  EXPECT_EQ(quantise(hi + 1.0, base, step, TextureEncoding::Linear), 255);
  EXPECT_EQ(quantise(lo - 1.0, base, step, TextureEncoding::Linear), 0);
}

replay::ReplayOptions bakeOptions(const fs::path& dir, const fs::path& strokes,
                                  const fs::path& scene, std::uint32_t size) {
  replay::ReplayOptions o;
  o.strokes = strokes;
  o.scene = scene;
  o.outDir = dir / "run";
  o.width = 320;
  o.height = 180;
  o.writeFrames = false;
  o.exportPath = dir / "mtoon.glb";
  o.validation = testing::validationFromEnvironment();
  MToonOptions mtoon;
  mtoon.texture.size = size;
  // the specification's encoding, whose levels the tests read back linearly
  mtoon.encoding = TextureEncoding::Linear;
  o.mtoon = mtoon;
  return o;
}

// Bilinear sampling with clamping, as the baked sampler reads the texture
// (LINEAR, CLAMP_TO_EDGE, no mipmaps), of 8-bit levels.
double sample(const unsigned char* texels, int size, glm::dvec2 uv) {
  const double x = uv.x * size - 0.5, y = uv.y * size - 0.5;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  const auto at = [&](int xi, int yi) {
    xi = std::clamp(xi, 0, size - 1);
    yi = std::clamp(yi, 0, size - 1);
    return static_cast<double>(texels[yi * size + xi]);
  };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
         fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
}

// The sample log baked at frame 0: LeePerrySmith's one material gets MToon
// with a texture whose value at each vertex's UV, through the factors, is
// the vertex's offset minus d0 (the export's offset attribute, bit for bit
// the editor's).
TEST_F(Bake, TextureGivesBackTheOffsetsAtTheVertices) {
  const fs::path dir = freshDir();
  constexpr std::uint32_t kSize = 1024;
  const auto options = bakeOptions(dir, testing::sourceDir() / "strokes/lee-shade-below-eye.json",
                                   testing::asset("LeePerrySmith/LeePerrySmith.glb"), kSize);
  const replay::ReplayResult result = replay::runReplay(options);
  EXPECT_TRUE(result.validationMessages.empty()) << result.validationMessages.front();
  ASSERT_TRUE(result.mtoon.has_value());
  ASSERT_EQ(result.mtoon->materials.size(), 1u);
  const MaterialShift& m = result.mtoon->materials[0];
  ASSERT_TRUE(m.textured);

  const Glb glb = readGlb(*options.exportPath);
  const json& ext = glb.gltf.at("materials").at(0).at("extensions").at("VRMC_materials_mtoon");
  EXPECT_EQ(ext.at("specVersion"), "1.0");
  EXPECT_DOUBLE_EQ(ext.at("shadingShiftFactor").get<double>(), m.shift);
  EXPECT_DOUBLE_EQ(ext.at("shadingToonyFactor").get<double>(), 0.99);
  const double scale = ext.at("shadingShiftTexture").at("scale").get<double>();
  EXPECT_DOUBLE_EQ(scale, m.scale);
  EXPECT_NE(std::find(glb.gltf.at("extensionsUsed").begin(), glb.gltf.at("extensionsUsed").end(),
                      "VRMC_materials_mtoon"),
            glb.gltf.at("extensionsUsed").end());
  EXPECT_EQ(glb.gltf.at("extras").at("locshade").at("mtoon").at("frame"), 0);
  const std::size_t texture = ext.at("shadingShiftTexture").at("index").get<std::size_t>();
  const std::size_t image = glb.gltf.at("textures").at(texture).at("source").get<std::size_t>();
  EXPECT_EQ(glb.gltf.at("images").at(image).at("mimeType"), "image/png");
  const auto png =
      viewBytes(glb, glb.gltf.at("images").at(image).at("bufferView").get<std::size_t>());
  int w = 0, h = 0, channels = 0;
  unsigned char* texels =
      stbi_load_from_memory(png.data(), static_cast<int>(png.size()), &w, &h, &channels, 1);
  ASSERT_NE(texels, nullptr);
  ASSERT_EQ(w, static_cast<int>(kSize));
  ASSERT_EQ(h, static_cast<int>(kSize));
  EXPECT_EQ(channels, 1);

  const scene::Scene scene = scene::load(*options.exportPath);
  const auto imported = replay::readEditedOffsets(scene);
  ASSERT_TRUE(imported.has_value());
  const scene::Primitive& prim = scene.primitive(scene.instances.at(0));
  const std::vector<float>& offsets = imported->offsets.at(0).at(0);
  const std::size_t columns = imported->columns.size();
  const double d0 = 0.5;       // the log's threshold (the default)
  std::vector<double> errors;  // at edited vertices
  std::size_t unedited = 0, exact = 0;
  for (std::size_t v = 0; v < prim.vertexCount(); ++v) {
    const double o = offsets[v * columns];
    const double baked = m.shift + sample(texels, w, prim.uvs[v]) / 255.0 * scale;
    if (o != 0.0) {
      errors.push_back(std::abs(baked - (o - d0)));
    } else {
      ++unedited;
      exact += baked == -d0 ? 1 : 0;
    }
  }
  stbi_image_free(texels);
  std::sort(errors.begin(), errors.end());
  ASSERT_GT(errors.size(), 100u);
  std::printf(
      "%zu edited vertices: error median %.5f, 99th percentile %.5f, max %.5f (step %.5f); "
      "%zu of %zu unedited exact\n",
      errors.size(), errors[errors.size() / 2], errors[errors.size() * 99 / 100], errors.back(),
      m.step, exact, unedited);
  // At an edited vertex: half a step of quantisation plus how far the
  // piecewise-linear surface moves within the texels the sampler blends
  // (the offsets vary fastest at the edit's boundary). Measured (1024^2):
  // median 0.0018, 99th percentile 0.0078, max 0.0083, step 0.0024.
  EXPECT_LE(errors[errors.size() / 2], m.step);
  EXPECT_LE(errors.back(), 0.02);
  // Unedited vertices away from the edit read offset 0 exactly (0 sits on a
  // level), so their band does not move at all.
  EXPECT_GE(exact, unedited * 95 / 100);
}

// What cannot be baked correctly is refused, naming the primitive or
// material, and nothing is written.
TEST_F(Bake, RefusesWhatOneTextureCannotHold) {
  const fs::path dir = freshDir();
  // spot.glb has no TEXCOORD_0.
  io::writeFileAtomically(dir / "spot.json", R"({"locshade": 1, "units": "diagonal", "strokes": [
    {"frame": 0, "brush": "intensity", "magnitude": 0.4, "radius": 0.1, "samples": [{"vertex": 100}]}]})");
  auto spot = bakeOptions(dir, dir / "spot.json", testing::asset("static/spot.glb"), 64);
  try {
    replay::runReplay(spot);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::InvalidInput);
    EXPECT_NE(std::string(e.what()).find("mesh 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("has no TEXCOORD_0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("the default material"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(*spot.exportPath));

  // lee-remove-dark paints where LeePerrySmith's UVs overlap.
  auto lee = bakeOptions(dir, testing::sourceDir() / "strokes/lee-remove-dark.json",
                         testing::asset("LeePerrySmith/LeePerrySmith.glb"), 1024);
  try {
    replay::runReplay(lee);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("material 0 'Material.002'"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("overlapping UVs"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(*lee.exportPath));

  auto noExport = spot;
  noExport.exportPath.reset();
  EXPECT_THROW(replay::runReplay(noExport), Error);
}

// A VRM 1.0 file keeps VRMC_vrm and the MToon settings it had; the bake
// sets only the shading fields.
TEST_F(Bake, VrmInputKeepsItsVrmData) {
  const fs::path dir = freshDir();
  Glb lee = readGlb(testing::asset("LeePerrySmith/LeePerrySmith.glb"));
  lee.gltf["extensionsUsed"] = {"VRMC_vrm", "VRMC_materials_mtoon"};
  lee.gltf["extensions"]["VRMC_vrm"] = {
      {"specVersion", "1.0"},
      {"meta", {{"name", "Lee"}, {"licenseUrl", "https://vrm.dev/licenses/1.0/"}}},
      {"humanoid", {{"humanBones", json::object()}}}};
  lee.gltf["materials"][0]["extensions"]["VRMC_materials_mtoon"] = {
      {"specVersion", "1.0"},
      {"outlineWidthMode", "worldCoordinates"},
      {"shadingShiftFactor", 0.3}};
  io::writeFileAtomically(dir / "lee.vrm.glb", io::glbBytes(lee.gltf, lee.bin, true, "test"));
  const auto options = bakeOptions(dir, testing::sourceDir() / "strokes/lee-light-region.json",
                                   dir / "lee.vrm.glb", 256);
  replay::runReplay(options);
  const Glb out = readGlb(*options.exportPath);
  EXPECT_EQ(out.gltf.at("extensions").at("VRMC_vrm"), lee.gltf["extensions"]["VRMC_vrm"]);
  const json& ext = out.gltf.at("materials").at(0).at("extensions").at("VRMC_materials_mtoon");
  EXPECT_EQ(ext.at("outlineWidthMode"), "worldCoordinates");
  EXPECT_NE(ext.at("shadingShiftFactor").get<double>(), 0.3);
  EXPECT_TRUE(ext.contains("shadingShiftTexture"));
  EXPECT_EQ(std::count(out.gltf.at("extensionsUsed").begin(), out.gltf.at("extensionsUsed").end(),
                       "VRMC_materials_mtoon"),
            1);
  EXPECT_NE(std::find(out.gltf.at("extensionsUsed").begin(), out.gltf.at("extensionsUsed").end(),
                      "VRMC_vrm"),
            out.gltf.at("extensionsUsed").end());
}

}  // namespace
}  // namespace locshade::bake
