// Degenerate geometry end to end: a height-field strip with zero-area
// triangles (three coincident vertices, one vertex used thrice, three
// collinear vertices), a non-manifold edge (three triangles on one edge) and
// isolated vertices (referenced by no index, one of them on a used vertex's
// position, so welded to it). The glTF is written here, loaded by
// scene::load, rendered, and edited by a light and a dark boundary stroke and
// a smoothing stroke across the degenerate area: every offset must be finite
// (the GPU finite checks run in tests too), the frame must show the mesh, and
// the validation layer must stay silent (CTest runs this under core, sync and
// GPU-assisted validation).
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "edit/stroke_log.h"
#include "error.h"
#include "replay/replay.h"
#include "scene/load.h"
#include "session/editor.h"
#include "session/shot.h"
#include "testing/assets.h"
#include "testing/gltf_builder.h"
#include "testing/gpu.h"

namespace locshade::replay {
namespace {

using session::Editor;
using session::resolveShot;
using session::Shot;
using session::StrokeRecord;

namespace fs = std::filesystem;
using nlohmann::json;

// The strip: kNx x kNy grid vertices over x in [0, 2], y in [0, 1], height
// z = 0.25 sin(3x). Under the light below, L.N crosses the 0.5 threshold
// between columns 4 and 5 (x ~ 0.55): the degenerate area sits on the shade
// boundary, so boundary strokes there have constraints on both sides.
constexpr std::uint32_t kNx = 17, kNy = 9;
constexpr std::uint32_t grid(std::uint32_t i, std::uint32_t j) {
  return j * kNx + i;
}
constexpr const char* kLight = R"("lights":[{"type":"directional","direction":[0.8,0,-0.6]}])";

float height(float x) {
  return 0.25f * std::sin(3.0f * x);
}

struct Degenerate {
  std::vector<float> positions;  // xyz per vertex
  std::vector<std::uint32_t> indices;
  std::uint32_t fin = 0;                  // the third triangle on a grid diagonal
  std::vector<std::uint32_t> isolated;    // referenced by no index
  std::vector<std::uint32_t> coincident;  // three copies of grid(4, 4)'s position
};

Degenerate degenerateStrip() {
  Degenerate d;
  auto vertex = [&](float x, float y, float z) {
    d.positions.insert(d.positions.end(), {x, y, z});
    return static_cast<std::uint32_t>(d.positions.size() / 3 - 1);
  };
  for (std::uint32_t j = 0; j < kNy; ++j)
    for (std::uint32_t i = 0; i < kNx; ++i) {
      const float x = 2.0f * float(i) / float(kNx - 1), y = float(j) / float(kNy - 1);
      vertex(x, y, height(x));
    }
  for (std::uint32_t j = 0; j + 1 < kNy; ++j)
    for (std::uint32_t i = 0; i + 1 < kNx; ++i) {
      const std::uint32_t a = grid(i, j);
      d.indices.insert(d.indices.end(), {a, a + 1, a + kNx, a + 1, a + kNx + 1, a + kNx});
    }
  auto at = [&](std::uint32_t v, int k) { return d.positions[3 * v + static_cast<unsigned>(k)]; };
  // Zero area: three distinct vertices at one position (welded to grid(4, 4)),
  // one vertex used three times, three collinear grid vertices of column 4.
  for (int k = 0; k < 3; ++k)
    d.coincident.push_back(vertex(at(grid(4, 4), 0), at(grid(4, 4), 1), at(grid(4, 4), 2)));
  d.indices.insert(d.indices.end(), d.coincident.begin(), d.coincident.end());
  d.indices.insert(d.indices.end(), {grid(5, 4), grid(5, 4), grid(5, 4)});
  d.indices.insert(d.indices.end(), {grid(4, 3), grid(4, 4), grid(4, 5)});
  // Non-manifold: the diagonal grid(5, 4)-grid(4, 5) of cell (4, 4) gets a
  // third triangle, a fin standing up from the surface.
  const std::uint32_t p = grid(5, 4), q = grid(4, 5);
  d.fin = vertex(0.5f * (at(p, 0) + at(q, 0)), 0.5f * (at(p, 1) + at(q, 1)),
                 0.5f * (at(p, 2) + at(q, 2)) + 0.2f);
  d.indices.insert(d.indices.end(), {p, q, d.fin});
  // Isolated: one above the area, one on grid(5, 5)'s position, one far off
  // to the side (still inside the strip's bounds in x and y).
  d.isolated.push_back(vertex(0.6f, 0.45f, 0.2f));
  d.isolated.push_back(vertex(at(grid(5, 5), 0), at(grid(5, 5), 1), at(grid(5, 5), 2)));
  d.isolated.push_back(vertex(1.9f, 0.1f, 0.0f));
  return d;
}

// The strip as a .gltf in `dir` (one data: URI buffer, no NORMAL: the loader
// computes them, falling back to (0, 0, 1) on the degenerate vertices).
fs::path writeStrip(const fs::path& dir, const Degenerate& d) {
  testing::GltfBuilder b;
  b.addAccessor(d.positions, testing::kFloat, "VEC3", d.positions.size() / 3);
  b.doc()["accessors"].back()["min"] = {0.0, 0.0, -0.25};
  b.doc()["accessors"].back()["max"] = {2.0, 1.0, 0.25};
  b.addAccessor(d.indices, testing::kUInt, "SCALAR", d.indices.size());
  b.doc()["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}};
  b.doc()["nodes"] = {{{"mesh", 0}, {"name", "strip"}}};
  b.doc()["scenes"] = {{{"nodes", {0}}}};
  b.doc()["scene"] = 0;
  return testing::writeGltf(dir, b.gltf(), "degenerate.gltf");
}

std::string vertex(std::uint32_t v) {
  return R"({"vertex":)" + std::to_string(v) + "}";
}

// Light across the shade boundary through the degenerate area, dark inside
// it, then smoothing over it.
std::string degenerateLog() {
  return std::string(R"({"locshade":1,)") + kLight + R"(,"strokes":[)" +
         R"({"frame":0,"brush":"light","radius":0.15,"band":0.1,"samples":[)" + vertex(grid(3, 4)) +
         "," + vertex(grid(6, 4)) + "]}," +
         R"({"frame":0,"brush":"dark","radius":0.1,"band":0.1,"samples":[)" + vertex(grid(4, 4)) +
         "," + vertex(grid(5, 5)) + "]}," +
         R"({"frame":0,"brush":"smooth","radius":0.2,"strength":0.5,"iterations":4,"samples":[)" +
         vertex(grid(4, 4)) + "," + vertex(grid(5, 4)) + "]}]}";
}

render::RenderSettings smallImage() {
  render::RenderSettings s;
  s.width = 64;
  s.height = 36;
  return s;
}

// Pixels that are not the clear colour (transparent black) in RGBA8.
std::size_t drawnPixels(const std::vector<std::uint8_t>& rgba) {
  std::size_t n = 0;
  for (std::size_t p = 0; p + 3 < rgba.size(); p += 4)
    n += (rgba[p] | rgba[p + 1] | rgba[p + 2] | rgba[p + 3]) != 0;
  return n;
}

void expectFinite(const std::vector<float>& offsets, const char* after) {
  ASSERT_FALSE(offsets.empty()) << after;
  for (std::size_t v = 0; v < offsets.size(); ++v)
    ASSERT_TRUE(std::isfinite(offsets[v])) << "vertex " << v << " after " << after;
}

class DegenerateTest : public testing::GpuTest {};

TEST_F(DegenerateTest, LoadsWithFiniteFallbackNormals) {
  const Degenerate d = degenerateStrip();
  const scene::Scene scene = scene::load(writeStrip(testing::tempDir(), d));
  const scene::Primitive& p = scene.primitive(scene.instances.at(0));
  ASSERT_EQ(p.vertexCount(), d.positions.size() / 3);
  ASSERT_EQ(p.indices, d.indices);
  for (std::size_t v = 0; v < p.normals.size(); ++v) {
    ASSERT_NEAR(glm::length(p.normals[v]), 1.0f, 1e-5f) << "vertex " << v;
  }
  // On no triangle, or only on zero-area ones: the documented (0, 0, 1).
  for (const std::uint32_t v : d.isolated) EXPECT_EQ(p.normals[v], glm::vec3(0, 0, 1)) << v;
  for (const std::uint32_t v : d.coincident) EXPECT_EQ(p.normals[v], glm::vec3(0, 0, 1)) << v;
}

// The three strokes through the Editor, as replay_stress_test drives them:
// each stroke's offsets finite, both boundary strokes found constraints, and
// a frame with the edits renders with the mesh on it.
TEST_F(DegenerateTest, StrokesOverTheDegenerateAreaGiveFiniteOffsets) {
  const Degenerate d = degenerateStrip();
  const scene::Scene scene = scene::load(writeStrip(testing::tempDir(), d));
  const edit::StrokeLog log = edit::parseStrokeLog(degenerateLog(), "degenerate.json");
  const Shot shot = resolveShot(log, scene, 16.0 / 9.0);
  render::Renderer renderer(context(), scene, smallImage());
  session::EditorSettings options;
  Editor editor(context(), renderer, shot, options);
  for (std::size_t i = 0; i < log.strokes.size(); ++i) editor.check(log.strokes[i], i);
  const char* names[] = {"the light stroke", "the dark stroke", "the smooth stroke"};
  std::vector<float> before(d.positions.size() / 3, 0.0f);
  for (std::size_t i = 0; i < log.strokes.size(); ++i) {
    const StrokeRecord record = editor.apply(log.strokes[i], i);
    EXPECT_GT(record.cVertices, 0u) << names[i];
    if (i < 2) {
      EXPECT_GT(record.constraints, 0u) << names[i];
      EXPECT_TRUE(std::isfinite(record.residual)) << names[i];
    }
    if (i == 0) {
      // The light stroke's D holds the degenerate vertices, but not the
      // isolated ones (no edge reaches them).
      const std::set<std::uint32_t> region(editor.lastRegion().begin(), editor.lastRegion().end());
      for (const std::uint32_t v : d.coincident) EXPECT_TRUE(region.count(v)) << v;
      EXPECT_TRUE(region.count(d.fin));
      EXPECT_TRUE(region.count(grid(4, 3)) && region.count(grid(4, 5)));
      EXPECT_FALSE(region.count(d.isolated[0]));
    }
    const std::vector<float> offsets = editor.keyframeOffsets(0, 0);
    expectFinite(offsets, names[i]);
    ASSERT_EQ(offsets.size(), before.size());  // one column: light 0, diffuse
    EXPECT_NE(offsets, before) << names[i] << " changed nothing";
    before = offsets;
  }
  // Welded copies share their offset: the coincident vertices and the
  // isolated vertex on grid(5, 5)'s position.
  for (const std::uint32_t v : d.coincident) EXPECT_EQ(before[v], before[grid(4, 4)]) << v;
  EXPECT_EQ(before[d.isolated[1]], before[grid(5, 5)]);

  const scene::Pose pose = shot.poseAt(0);
  render::FrameState state = shot.frameState(0, pose);
  state.offsets = editor.offsetsAt(0);
  const render::FrameImage image = renderer.render(state);
  ASSERT_EQ(image.pixels.size(), std::size_t{64} * 36 * 4);
  EXPECT_GT(drawnPixels(image.pixels), 64u * 36u / 10u) << "the strip covers little of the frame";
}

// A sample on an isolated vertex (on no triangle): growth starts at the
// vertex itself and follows no edge, so C is that vertex alone and only its
// offset changes, by the full magnitude (d = 0 on the centreline).
TEST_F(DegenerateTest, SampleOnAnIsolatedVertexEditsItAlone) {
  const Degenerate d = degenerateStrip();
  const scene::Scene scene = scene::load(writeStrip(testing::tempDir(), d));
  const std::string text = std::string(R"({"locshade":1,)") + kLight + R"(,"strokes":[)" +
                           R"({"frame":0,"brush":"intensity","magnitude":0.3,"radius":0.2,)" +
                           R"("samples":[)" + vertex(d.isolated[0]) + "]}]}";
  const edit::StrokeLog log = edit::parseStrokeLog(text, "isolated.json");
  const Shot shot = resolveShot(log, scene, 16.0 / 9.0);
  render::Renderer renderer(context(), scene, smallImage());
  session::EditorSettings options;
  Editor editor(context(), renderer, shot, options);
  for (std::size_t i = 0; i < log.strokes.size(); ++i) editor.check(log.strokes[i], i);
  EXPECT_EQ(editor.apply(log.strokes[0], 0).cVertices, 1u);
  const std::vector<float> offsets = editor.keyframeOffsets(0, 0);
  expectFinite(offsets, "the intensity stroke");
  for (std::size_t v = 0; v < offsets.size(); ++v) {
    if (v == d.isolated[0]) {
      EXPECT_NEAR(offsets[v], 0.3f, 1e-6f);
    } else {
      EXPECT_EQ(offsets[v], 0.0f) << "vertex " << v;
    }
  }
}

// The whole replay from files: the PNG is written and shows the strip.
TEST(DegenerateReplay, ReplayWritesTheFrame) {
  const Degenerate d = degenerateStrip();
  const fs::path dir = testing::tempDir();
  ReplayOptions o;
  o.scene = writeStrip(dir, d);
  o.strokes = dir / "degenerate.json";
  std::ofstream(o.strokes) << degenerateLog();
  o.outDir = dir / "out";
  o.width = 64;
  o.height = 36;
  o.validation = testing::validationFromEnvironment();
  const ReplayResult r = runReplay(o);
  EXPECT_TRUE(r.validationMessages.empty())
      << r.validationMessages.size() << " validation message(s), first: "
      << (r.validationMessages.empty() ? "" : r.validationMessages.front());
  ASSERT_EQ(r.strokes.size(), 3u);
  const fs::path frame = o.outDir / frameFileName(0, ImageFormat::Png);
  ASSERT_TRUE(fs::exists(frame));
  EXPECT_TRUE(fs::exists(o.outDir / "report.json"));
  OIIO::ImageBuf image(frame.string());
  ASSERT_TRUE(image.read(0, 0, true, OIIO::TypeDesc::UINT8)) << frame;
  ASSERT_EQ(image.spec().nchannels, 4);
  std::vector<std::uint8_t> pixels(std::size_t{o.width} * o.height * 4);
  ASSERT_TRUE(image.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, pixels.data()));
  EXPECT_GT(drawnPixels(pixels), std::size_t{o.width} * o.height / 10);
}

}  // namespace
}  // namespace locshade::replay
