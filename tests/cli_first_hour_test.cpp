// A user's own asset in the first hour, through the command line: the first
// picture of every rigged asset (upright, both tones), `info`, the up-axis
// rule, --animation, strokes that warn when the mesh is coarser than the
// brush, pick of several points, formats that are not glTF, progress and the
// summary, locshade-paint --version. The shared assets (../shared/assets,
// never bundled) are measured by path when present.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/framing.h"
#include "render/view.h"
#include "scene/load.h"
#include "scene/pose.h"
#include "scene/reference.h"
#include "testing/assets.h"
#include "testing/cli.h"

namespace locshade {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using testing::CliRun;

// Runs `binary <args>` in `cwd` (a shell command line: quote paths).
CliRun run(const std::string& binary, const std::string& args, const fs::path& cwd) {
  return testing::runCli(binary, args, cwd);
}

CliRun replay(const std::string& args, const fs::path& cwd) {
  return run(LOCSHADE_REPLAY_BINARY, args, cwd);
}

std::string q(const fs::path& path) {
  return "'" + path.string() + "'";
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A shared asset (../shared/assets/gltf/<relative>, beside the repository or
// its worktree; LOCSHADE_SHARED_ASSETS overrides), or nullopt.
std::optional<fs::path> sharedAsset(const std::string& relative) {
  std::vector<fs::path> roots;
  if (const char* env = std::getenv("LOCSHADE_SHARED_ASSETS")) roots.emplace_back(env);
  roots.push_back(testing::sourceDir() / ".." / "shared" / "assets");
  roots.push_back(testing::sourceDir() / ".." / ".." / "shared" / "assets");
  for (const fs::path& root : roots)
    if (fs::exists(root / "gltf" / relative)) return root / "gltf" / relative;
  return std::nullopt;
}

constexpr const char* kEmptyLog = R"({"locshade": 1, "units": "diagonal", "strokes": []})";

// ---- the first picture -------------------------------------------------------------

struct Tones {
  double covered = 0.0, lit = 0.0, shade = 0.0;  // fractions: of the image, of the covered
  double tall = 0.0, wide = 0.0;  // the covered pixels' extent, fractions of the image
};

// The `--view classes` frame: light 0's class in red (0 shade, 128 lit, 255
// highlight) where alpha > 0.
Tones tonesOf(const fs::path& png) {
  OIIO::ImageBuf image(png.string());
  const OIIO::ImageSpec& spec = image.spec();
  std::vector<unsigned char> px(std::size_t(spec.width) * std::size_t(spec.height) * 4);
  image.get_pixels(OIIO::ROI(0, spec.width, 0, spec.height, 0, 1, 0, 4), OIIO::TypeDesc::UINT8,
                   px.data());
  std::size_t covered = 0, lit = 0, shade = 0;
  int x0 = spec.width, x1 = -1, y0 = spec.height, y1 = -1;
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x) {
      const unsigned char* p = &px[(std::size_t(y) * std::size_t(spec.width) + std::size_t(x)) * 4];
      if (p[3] == 0) continue;
      ++covered;
      (p[0] >= 128 ? lit : shade) += 1;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  Tones t;
  t.covered = double(covered) / double(px.size() / 4);
  t.lit = covered ? double(lit) / double(covered) : 0.0;
  t.shade = covered ? double(shade) / double(covered) : 0.0;
  t.tall = double(y1 - y0 + 1) / spec.height;
  t.wide = double(x1 - x0 + 1) / spec.width;
  return t;
}

TEST(FirstHour, EveryRiggedAssetIsUprightFramedAndShowsBothTones) {
  const fs::path dir = testing::tempDir();
  write(dir / "empty.json", kEmptyLog);
  // SimpleSkin is left out: a flat strip bending in its own plane has one
  // normal at every vertex in every frame, so no directional light gives it
  // two tones.
  std::vector<std::pair<std::string, fs::path>> assets;
  for (const char* a : {"Fox/Fox.glb", "CesiumMan/CesiumMan.gltf", "RiggedFigure/RiggedFigure.gltf",
                        "RiggedSimple/RiggedSimple.glb", "RobotExpressive/RobotExpressive.glb"})
    assets.emplace_back(a, testing::asset(a));
  std::size_t shared = 0;
  for (const char* a : {"Knight/Knight.glb", "Fox/Fox.glb", "CesiumMan/CesiumMan.gltf",
                        "RiggedFigure/RiggedFigure.gltf", "RobotExpressive/RobotExpressive.glb"})
    if (const auto path = sharedAsset(a)) {
      assets.emplace_back(std::string("shared ") + a, *path);
      ++shared;
    }
  if (!shared) std::printf("(no ../shared/assets here: the bundled rigged assets only)\n");
  for (const auto& [name, path] : assets) {
    const std::string out = "out" + std::to_string(&name - &assets[0].first);
    const CliRun r = replay("empty.json " + q(path) +
                                " --frames 0 --size 192x108 --view classes "
                                "--background transparent -q -o " +
                                out,
                            dir);
    ASSERT_EQ(r.code, 0) << name << "\n" << r.err;
    const json report = json::parse(testing::readFile(dir / out / "report.json"));
    EXPECT_EQ(report["scene"]["up_axis"]["axis"], "y") << name;
    EXPECT_EQ(report["views"][0]["camera"]["up"], json::array({0.0, 1.0, 0.0})) << name;
    const Tones t = tonesOf(dir / out / "frame.0000.png");
    // Framed: the silhouette spans most of the frame's height or width.
    EXPECT_GE(std::max(t.tall, t.wide), 0.8) << name << ": tall " << t.tall << " wide " << t.wide;
    EXPECT_GE(t.lit, 0.05) << name << ": lit " << t.lit << " of " << t.covered;
    EXPECT_GE(t.shade, 0.05) << name << ": shade " << t.shade << " of " << t.covered;
  }
}

// ---- the up axis: glTF's +Y for rigged or animated scenes ---------------------------

TEST(FirstHour, RiggedOrAnimatedScenesAreYUpWhateverTheirShape) {
  const scene::Scene fox = scene::load(testing::asset("Fox/Fox.glb"));
  const scene::Bounds bounds = scene::sceneBounds(fox, scene::evaluatePose(fox, 0, 0.0));
  const glm::dvec3 e = bounds.max - bounds.min;
  ASSERT_GT(e.z, render::kZUpRatio * e.y);  // by its bounds alone, Z up
  const render::UpChoice up = render::chooseUpAxis(fox, bounds);
  EXPECT_EQ(up.axis, render::UpAxis::Y);
  EXPECT_EQ(up.reason, "glTF's +Y: the scene is rigged");
  const scene::Scene box = scene::load(testing::asset("BoxAnimated/BoxAnimated.glb"));
  EXPECT_EQ(render::chooseUpAxis(box, bounds).reason, "glTF's +Y: the scene is animated");
  // A static scene tallest along Z keeps the Z-up guess (a converter's export).
  const scene::Scene spot = scene::load(testing::asset("static/spot.glb"));
  scene::Bounds tall{{-1.0, -1.0, -2.0}, {1.0, 1.0, 2.0}};
  EXPECT_EQ(render::chooseUpAxis(spot, tall).axis, render::UpAxis::Z);
  EXPECT_EQ(render::chooseUpAxis(spot, scene::Bounds{{-1, -2, -1}, {1, 2, 1}}).axis,
            render::UpAxis::Y);
}

// ---- the camera frames the silhouette, without far outliers -------------------------

TEST(FirstHour, DefaultCameraFitsEveryVertexWithTheMarginAndLeavesFarOutliersOut) {
  const scene::Scene fox = scene::load(testing::asset("Fox/Fox.glb"));
  const scene::Pose pose = scene::evaluatePose(fox, 0, 0.0);
  const scene::Bounds bounds = scene::sceneBounds(fox, pose);
  const double aspect = 16.0 / 9.0;
  const render::Framing f = render::frameSubject(fox, pose, bounds, aspect, render::UpAxis::Y);
  EXPECT_EQ(f.box.min, bounds.min);  // nothing of the fox is an outlier
  EXPECT_EQ(f.box.max, bounds.max);
  const render::CameraState camera = render::defaultCamera(f, render::UpAxis::Y);
  const double tanV = std::tan(0.5 * camera.yfov), tanH = tanV * aspect;
  double widest = 0.0;  // of |x| / (tan * depth), over every vertex: 1 / margin at most
  for (const scene::Instance& i : fox.instances)
    for (const glm::dvec3& p : scene::deformReference(fox, pose, i).positions) {
      const double depth = camera.eye.z - p.z;
      ASSERT_GT(depth, 0.0);
      widest = std::max({widest, std::abs(p.y - camera.target.y) / (tanV * depth),
                         std::abs(p.x - camera.target.x) / (tanH * depth)});
    }
  EXPECT_NEAR(widest, 1.0 / render::kFramingMargin, 1e-9);  // in view, and no farther than needed
  // A vertex far away on a tiny triangle is an outlier: the box leaves it out.
  scene::Scene stray = fox;
  scene::Primitive& prim = stray.meshes[0].primitives[0];
  const auto base = static_cast<std::uint32_t>(prim.positions.size());
  for (const glm::vec3& offset :
       {glm::vec3(0.0f), glm::vec3(0.01f, 0, 0), glm::vec3(0, 0.01f, 0)}) {
    prim.positions.push_back(glm::vec3(5000.0f, 0.0f, 0.0f) + offset);
    prim.normals.push_back(glm::vec3(0, 0, 1));
    prim.joints.push_back(prim.joints[0]);
    prim.weights.push_back(prim.weights[0]);
  }
  if (!prim.uvs.empty()) prim.uvs.resize(prim.positions.size());
  if (!prim.baseColors.empty()) prim.baseColors.resize(prim.positions.size(), glm::vec4(1.0f));
  prim.indices.insert(prim.indices.end(), {base, base + 1, base + 2});
  const scene::Pose strayPose = scene::evaluatePose(stray, 0, 0.0);
  const scene::Bounds wide = scene::sceneBounds(stray, strayPose);
  ASSERT_GT(wide.max.x, 1000.0);
  const render::Framing g = render::frameSubject(stray, strayPose, wide, aspect, render::UpAxis::Y);
  EXPECT_LT(g.box.max.x, 100.0);
  EXPECT_LT(g.distance, 2.0 * f.distance);
}

// ---- the default key light leaves shade to paint on ---------------------------------

TEST(FirstHour, DefaultKeyLightIsAStudioKeyFromTheUpperLeft) {
  render::CameraState camera;  // at +Z looking along -Z, +Y up
  camera.eye = {0.0, 0.0, 5.0};
  const render::LightState key = render::defaultLight(camera);
  const glm::dvec3 towards = -key.direction;
  EXPECT_NEAR(glm::degrees(std::acos(glm::dot(towards, glm::dvec3(0, 0, 1)))), 54.7356, 1e-3);
  EXPECT_GT(towards.y, 0.0);  // from above
  EXPECT_LT(towards.x, 0.0);  // from the camera's left
  // A face towards the camera is lit (0.577 > 0.5); one facing right or down is in shade.
  EXPECT_NEAR(glm::dot(towards, glm::dvec3(0, 0, 1)), 1.0 / std::sqrt(3.0), 1e-12);
  EXPECT_LT(glm::dot(towards, glm::dvec3(1, 0, 0)), 0.5);
  EXPECT_LT(glm::dot(towards, glm::dvec3(0, -1, 0)), 0.5);
}

// ---- info -----------------------------------------------------------------------------

TEST(FirstHour, InfoDescribesTheFoxAsTheReportAndThePainterDo) {
  const fs::path dir = testing::tempDir();
  const std::string fox = q(testing::asset("Fox/Fox.glb"));
  CliRun r = replay("info " + fox, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* fact :
       {"1 target(s), 3 clip(s), 0 morph target(s); the shot: 83 frame(s) at 24 fps",
        "\"fox\" (node \"fox\", mesh \"fox1\"): 1728 vertices, 576 triangles, skinned, normals "
        "computed",
        "\"Survey\"", "<- plays: the first of the scene's 3 clip(s)", "\"Walk\"", "17 frames",
        "up axis: y: glTF's +Y: the scene is rigged", "looking along -Z with +Y up",
        "--up z turns it", "normals of \"fox\" (the file has none", "diagonal 164.9"})
    EXPECT_CONTAINS(r.out, fact);
  r = replay("info " + fox + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const json info = json::parse(r.out);
  const json& target = info.at("targets")[0];
  EXPECT_EQ(target.at("vertices"), 1728);
  EXPECT_EQ(target.at("triangles"), 576);
  EXPECT_TRUE(target.at("skinned").get<bool>());
  EXPECT_TRUE(target.at("normals_computed").get<bool>());
  // The fox's triangles are its own (3 vertices each): the cover radius of a
  // triangle is at most its longest edge, its median edge below both.
  const double median = target["median_edge"]["scene_units"],
               cover = target["cover_radius"]["scene_units"],
               longest = target["longest_edge"]["scene_units"];
  EXPECT_GT(median, 0.0);
  EXPECT_LE(cover, longest);
  EXPECT_GE(cover, 0.5 * median);
  EXPECT_NEAR(
      target["median_edge"]["diagonal"].get<double>() * info["bounds"]["diagonal"].get<double>(),
      median, 1e-9);
  EXPECT_EQ(info.at("clips").size(), 3u);
  EXPECT_EQ(info["clips"][1]["name"], "Walk");
  EXPECT_EQ(info["clip"]["name"], "Survey");
  EXPECT_EQ(info["camera"]["source"], "default");
  // report.json's "scene" holds the same facts.
  write(dir / "empty.json", kEmptyLog);
  r = replay("empty.json " + fox + " --frames 0 --size 64x36 -o out", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  json scene = json::parse(testing::readFile(dir / "out" / "report.json")).at("scene");
  json expected =
      json::parse(replay("info " + fox + " --log empty.json --size 64x36 --json", dir).out);
  EXPECT_EQ(scene, expected);
  // The summary says the camera was chosen, and how to change it; and what was computed.
  EXPECT_CONTAINS(r.out, "note: camera: the default (no camera in the log or the scene)");
  EXPECT_CONTAINS(r.out, "note: computed normals of \"fox\"");
}

// ---- --animation -------------------------------------------------------------------

TEST(FirstHour, AnimationOptionPlaysAClipAndAConflictIsRefused) {
  const fs::path dir = testing::tempDir();
  const std::string fox = q(testing::asset("Fox/Fox.glb"));
  write(dir / "empty.json", kEmptyLog);
  for (const char* clip : {"Walk", "1"}) {
    const std::string out = std::string("walk") + clip;
    const CliRun r = replay(
        "empty.json " + fox + " --animation " + clip + " --frames 0 --size 64x36 -q -o " + out,
        dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const json report = json::parse(testing::readFile(dir / out / "report.json"));
    EXPECT_EQ(report["scene"]["clip"]["name"], "Walk");
    EXPECT_EQ(report["scene"]["clip"]["why"], std::string("--animation ") + clip);
    EXPECT_EQ(report["frame_count"], 17);
    EXPECT_EQ(report["settings"]["animation"], clip);
  }
  CliRun r = replay("empty.json " + fox + " --animation Wolk -o x", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "--animation: the scene has no clip \"Wolk\" (did you mean \"Walk\"?)");
  EXPECT_CONTAINS(r.err, "0 \"Survey\", 1 \"Walk\", 2 \"Run\"");
  write(dir / "run.json", R"({"locshade": 1, "animation": "Run", "strokes": []})");
  r = replay("run.json " + fox + " --animation Walk -o x", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err,
                  "--animation Walk (clip 1) conflicts with the log's \"animation\" (clip 2 "
                  "\"Run\") in run.json");
  EXPECT_FALSE(fs::exists(dir / "x"));
  // the same clip by another name is no conflict
  r = replay("run.json " + fox + " --animation 2 --frames 0 --size 64x36 -q -o same", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  r = replay("pick " + fox + " --animation Run --frame 20 --screen 0.5,0.5 --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["frame_count"], 28);
}

// ---- strokes that warn when the mesh is coarser than the brush ---------------------

// One dark stroke through the pick of `screen` on `scene`'s default view.
std::string darkStroke(const fs::path& dir, const std::string& scene, const std::string& target,
                       const std::string& screen, double radius, double band) {
  const CliRun p = replay("pick " + scene + " --screen \"" + screen + "\" --json", dir);
  const json samples = json::parse(p.out).at("stroke").at("samples");
  return json{{"locshade", 1},
              {"units", "diagonal"},
              {"strokes",
               {{{"frame", 0},
                 {"brush", "dark"},
                 {"target", target},
                 {"radius", radius},
                 {"band", band},
                 {"samples", samples}}}}}
      .dump();
}

TEST(FirstHour, ACoarseStrokeWarnsWithTheRadiusThatReaches) {
  const fs::path dir = testing::tempDir();
  const std::string fox = q(testing::asset("Fox/Fox.glb"));
  write(dir / "coarse.json",
        darkStroke(dir, fox, "fox", "0.45,0.3 0.46,0.32 0.47,0.34", 0.03, 0.02));
  CliRun r = replay("coarse.json " + fox + " --frames 0 --size 64x36 -o out", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_CONTAINS(r.err,
                  "locshade-replay: warning: coarse.json: strokes[0]: 1 of its 3 sample "
                  "points is not dark after the stroke: the mesh there is coarser than the "
                  "brush (edges of 0.0524 under them, radius 0.03)");
  EXPECT_CONTAINS(r.err, "radius 0.059 reaches them");
  const json report = json::parse(testing::readFile(dir / "out" / "report.json"));
  const json& stroke = report["strokes"][0];
  EXPECT_EQ(stroke["frac_C_ok"], 1.0);  // C did what it was asked: the points did not follow
  EXPECT_EQ(stroke["samples_checked"], 3);
  EXPECT_EQ(stroke["samples_wrong"], 1);
  EXPECT_EQ(stroke["samples_coarse"], 1);
  EXPECT_NEAR(stroke["reach_radius"].get<double>(), 0.0588, 1e-4);
  ASSERT_EQ(report["warnings"].size(), 1u);
  EXPECT_EQ(report["warnings"][0], "coarse.json: " + stroke["warning"].get<std::string>());
  // --strict: an error before anything is written
  r = replay("coarse.json " + fox + " --frames 0 --size 64x36 -o strict --strict", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(dir / "strict"));
  // at the radius it names, every corner of that point's triangle is painted
  json log = json::parse(testing::readFile(dir / "coarse.json"));
  log["strokes"][0]["radius"] = 0.059;
  write(dir / "reach.json", log.dump());
  r = replay("reach.json " + fox + " --frames 0 --size 64x36 -q -o reach", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(
      json::parse(testing::readFile(dir / "reach" / "report.json"))["strokes"][0]["samples_coarse"],
      0);
}

TEST(FirstHour, TheKnightsCoarseHeadStrokeWarnsAndTheRadiusItNamesWorks) {
  const auto knight = sharedAsset("Knight/Knight.glb");
  if (!knight) GTEST_SKIP() << "../shared/assets/gltf/Knight/Knight.glb is not here";
  const fs::path dir = testing::tempDir();
  write(dir / "head.json", darkStroke(dir, q(*knight), "Knight_Head",
                                      "0.455,0.36 0.465,0.36 0.475,0.36", 0.012, 0.01));
  CliRun r = replay("head.json " + q(*knight) + " --frames 0 --size 64x36 -o out --profile", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_CONTAINS(r.out, "1.0000    0.0000");  // frac_C_ok 1, region error 0, as the user saw
  EXPECT_CONTAINS(r.err,
                  "2 of its 3 sample points are not dark after the stroke: the mesh there "
                  "is coarser than the brush");
  EXPECT_CONTAINS(r.err, "radius 0.031 reaches them");
  json log = json::parse(testing::readFile(dir / "head.json"));
  log["strokes"][0]["radius"] = 0.031;
  write(dir / "reach.json", log.dump());
  r = replay("reach.json " + q(*knight) + " --frames 0 --size 64x36 -q -o reach --strict", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(
      json::parse(testing::readFile(dir / "reach" / "report.json"))["strokes"][0]["samples_wrong"],
      0);
}

// ---- pick: several points as one stroke ---------------------------------------------

TEST(FirstHour, PickTakesSeveralPointsAsOneStrokesSamples) {
  const fs::path dir = testing::tempDir();
  const std::string fox = q(testing::asset("Fox/Fox.glb"));
  CliRun r =
      replay("pick " + fox + " --screen \"0.46,0.38 0.01,0.01\" --screen 0.50,0.38 --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["points"].size(), 3u);
  EXPECT_FALSE(j["points"][1]["hit"].get<bool>());
  EXPECT_EQ(j["stroke"]["target"], "fox");
  ASSERT_EQ(j["stroke"]["samples"].size(), 2u);  // the miss is left out, and said
  EXPECT_EQ(j["stroke"]["samples"][0], j["points"][0]["sample"]);
  EXPECT_EQ(j["stroke"]["samples"][1], j["points"][2]["sample"]);
  EXPECT_EQ(j["triangle"], j["points"][0]["triangle"]);  // one point's fields stay at the top
  EXPECT_CONTAINS(j["warnings"].dump(), "--screen point 2 hits no surface");
  // human output: a "samples" array to paste
  r = replay("pick " + fox + " --screen \"0.46,0.38 0.50,0.38\"", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_CONTAINS(r.out,
                  "\"samples\" of one stroke (with \"target\": \"fox\"), 2 of the 2 points:");
  EXPECT_CONTAINS(r.out, "  \"samples\": [{\"triangle\":");
  // --up as the replay's: the same rays
  r = replay("pick " + fox + " --up z --screen 0.5,0.5 --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["camera"]["up"], json::array({0.0, 0.0, 1.0}));
  r = replay("pick " + fox + " --screen 0.5", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "--screen: expected U,V such as 0.5,0.4");
}

// ---- formats that are not glTF --------------------------------------------------------

TEST(FirstHour, AnObjIsRefusedWithWhatItIsAndHowToConvertIt) {
  const fs::path dir = testing::tempDir();
  write(dir / "cube.obj", "# a cube\nmtllib cube.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write(dir / "empty.json", kEmptyLog);
  for (const std::string args : {"info cube.obj", "empty.json cube.obj -o x"}) {
    const CliRun r = replay(args, dir);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_CONTAINS(r.err,
                    "cube.obj: is a Wavefront OBJ file, not glTF 2.0: locshade reads .gltf "
                    "and .glb files only");
    EXPECT_CONTAINS(r.err, "npx obj2gltf -i model.obj -o model.glb");
    EXPECT_EQ(r.err.find("json.exception"), std::string::npos) << r.err;
  }
  write(dir / "model.fbx", std::string("Kaydara FBX Binary  \0\x1a\0", 23));
  EXPECT_CONTAINS(replay("info model.fbx", dir).err, "is an FBX file, not glTF 2.0");
}

// ---- progress and the summary --------------------------------------------------------

TEST(FirstHour, ProgressShowsOffATerminalAndTheSummaryNamesEveryFile) {
  const fs::path dir = testing::tempDir();
  const std::string sample = q(testing::sourceDir() / "strokes" / "cesiumman-animated.json") + " " +
                             q(testing::asset("CesiumMan/CesiumMan.gltf"));
  CliRun r = replay(sample + " --frames 0-9 --size 64x36 -o out --export out/edited.glb", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_CONTAINS(r.err, "frame 10/10 (100 %)");  // stderr is a file here, not a terminal
  EXPECT_CONTAINS(r.out,
                  "wrote out/frame.0000.png .. out/frame.0009.png, out/edited.glb, "
                  "out/report.json");
  r = replay(sample + " --frames 0-9 --size 64x36 -o out -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("frame "), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

// ---- locshade-paint --version --------------------------------------------------------

TEST(FirstHour, PainterVersionNeedsNoSceneAndHelpPointsToTheGuide) {
  const fs::path dir = testing::tempDir();
  CliRun r = run(LOCSHADE_PAINT_BINARY, "--version", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.starts_with("locshade-paint ")) << r.out;
  r = run(LOCSHADE_PAINT_BINARY, "--help", dir);
  EXPECT_EQ(r.code, 0);
  EXPECT_CONTAINS(r.out, "ssh -L 8080:127.0.0.1:PORT");
  EXPECT_CONTAINS(r.out, "--animation");
  EXPECT_CONTAINS(r.out, "README.md");
}

}  // namespace
}  // namespace locshade
