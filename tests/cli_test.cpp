// locshade-replay as a new user meets it:
// one test per mistake people make, each checking the exit code and that
// the message names the file, field and value; `pick`; what report.json
// says; the first pictures (background, framing, -q, device line); every
// --help example run as written from a clone.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "edit/stroke_log.h"
#include "replay/import.h"
#include "scene/load.h"
#include "scene/pose.h"
#include "scene/reference.h"
#include "testing/assets.h"
#include "testing/cli.h"
#include "testing/gltf_builder.h"

namespace locshade {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using testing::CliRun;

// Runs `locshade-replay <args>` in `cwd` (a shell command line: quote paths).
CliRun replay(const std::string& args, const fs::path& cwd) {
  return testing::runCli(LOCSHADE_REPLAY_BINARY, args, cwd);
}

std::string src(const std::string& relative) {
  return "'" + (testing::sourceDir() / relative).string() + "'";
}

// A folder holding `strokes` and `assets` links to the source tree, as a
// fresh clone has them, for commands written relative to a clone.
fs::path cloneLike(const fs::path& parent) {
  const fs::path dir = parent / "clone";
  fs::create_directories(dir);
  for (const char* name : {"strokes", "assets"})
    if (!fs::exists(dir / name))
      fs::create_directory_symlink(testing::sourceDir() / name, dir / name);
  return dir;
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// ---- every --help example runs from a clone ---------------------------------

std::vector<std::string> examplesOf(const std::string& help) {
  std::vector<std::string> commands;
  std::istringstream lines(help);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t at = line.find("locshade-replay ");
    if (line.starts_with("    locshade-replay ")) commands.push_back(line.substr(at + 16));
  }
  return commands;
}

TEST(Cli, EveryHelpExampleRunsFromAClone) {
  const fs::path dir = testing::tempDir();
  const fs::path clone = cloneLike(dir);
  for (const std::string help : {"--help", "pick --help", "info --help"}) {
    const CliRun h = replay(help, dir);
    ASSERT_EQ(h.code, 0) << h.err;
    const std::vector<std::string> examples = examplesOf(h.out);
    EXPECT_GE(examples.size(), help == "--help" ? 5u : 2u) << h.out;
    EXPECT_CONTAINS(h.out, "README.md");
    for (const std::string& example : examples) {
      const CliRun r = replay(example, clone);
      EXPECT_EQ(r.code, 0) << "locshade-replay " << example << "\n" << r.err;
    }
  }
}

// ---- CLI11's errors: the program's prefix, the option, a did-you-mean ----------

TEST(Cli, UsageErrorsArePrefixedAndSuggest) {
  const fs::path dir = testing::tempDir();
  const std::string sample =
      src("strokes/cesiumman-animated.json") + " " + src("assets/CesiumMan/CesiumMan.gltf");
  const std::pair<std::string, std::string> cases[] = {
      {sample + " --format jpg",
       "locshade-replay: error: --format: expected one of png, exr, got 'jpg'"},
      {sample + " --frams 3",
       "locshade-replay: error: unknown option --frams (did you mean --frames?)"},
      {sample + " --view contour", "got 'contour' (did you mean contours?)"},
      {src("strokes/cesiumman-animated.json"), "locshade-replay: error: SCENE is required"},
      {sample + " --bake mtoon -o bake", "--bake mtoon: needs --export PATH.glb"},
      {sample + " --bake-frame 3 -o bake", "--bake-frame requires --bake"},
      {sample + " --bake mtoon --export bake.glb --bake-encoding srg -o bake",
       "got 'srg' (did you mean srgb?)"},
      {sample + " --bake mtoon --export bake.glb --bake-size 9000 -o bake",
       "--bake-size: 1..8192 texels per side, got 9000"},
  };
  for (const auto& [args, message] : cases) {
    const CliRun r = replay(args, dir);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_CONTAINS(r.err, message);
  }
  EXPECT_FALSE(fs::exists(dir / "bake"));
}

// ---- a scene where the log belongs -----------------------------------------------

TEST(Cli, SwappedArgumentsSayWhatWasFound) {
  const fs::path dir = testing::tempDir();
  const CliRun r = replay(
      src("assets/CesiumMan/CesiumMan.gltf") + " " + src("strokes/cesiumman-animated.json"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "CesiumMan.gltf: expected a stroke log, found a glTF scene");
  EXPECT_CONTAINS(r.err, "the stroke log comes first");
  const CliRun glb =
      replay(src("assets/static/spot.glb") + " " + src("assets/static/spot.glb"), dir);
  EXPECT_EQ(glb.code, 2);
  EXPECT_CONTAINS(glb.err, "spot.glb: expected a stroke log (JSON text), found a binary glTF");
}

// ---- messages name the file; an unknown target lists the names ----------------

TEST(Cli, StrokeErrorsNameTheFileAndTheChoices) {
  const fs::path dir = testing::tempDir();
  write(
      dir / "miss.json",
      R"({"locshade":1,"strokes":[{"frame":0,"brush":"dark","radius":0.05,"samples":[{"screen":[0.01,0.01]}]}]})");
  CliRun r = replay("miss.json " + src("assets/static/spot.glb"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "miss.json: strokes[0].samples[0].screen: the ray through (0.01");
  write(
      dir / "hed.json",
      R"({"locshade":1,"strokes":[{"frame":0,"brush":"dark","target":"Hed","radius":0.05,"samples":[{"vertex":1}]}]})");
  r = replay("hed.json " + src("assets/BoxAnimated/BoxAnimated.glb"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "hed.json: strokes[0].target: no node or mesh named \"Hed\"");
  EXPECT_CONTAINS(r.err, "\"inner_box\"");
  EXPECT_CONTAINS(r.err, "\"outer_box\"");
}

// ---- a painted area with no boundary -------------------------------------------

TEST(Cli, WholeSurfacePaintedSaysSo) {
  const fs::path dir = testing::tempDir();
  for (const char* brush : {"light", "dark"}) {
    write(dir / "big.json", std::string(R"({"locshade":1,"strokes":[{"frame":0,"brush":")") +
                                brush + R"(","radius":5,"samples":[{"vertex":100}]}]})");
    for (const char* skip : {"", " --skip-noop-strokes"}) {
      const CliRun r = replay("big.json " + src("assets/static/spot.glb") + skip + " -o out", dir);
      EXPECT_EQ(r.code, 2) << brush << skip;
      EXPECT_CONTAINS(r.err, "big.json: strokes[0].radius: the painted area covers the whole");
      EXPECT_CONTAINS(r.err, "|C| = 2930 of its 2930 vertices; radius 5 scene units");
      EXPECT_CONTAINS(r.err, "the scene's diagonal is 2.588");
      EXPECT_EQ(r.err.find("already"), std::string::npos) << r.err;
    }
  }
}

// ---- frames past the end: a warning, an error with --strict --------------------

TEST(Cli, FramesPastTheEndWarnAndStrictRefuses) {
  const fs::path dir = testing::tempDir();
  write(
      dir / "late.json",
      R"({"locshade":1,"units":"diagonal","strokes":[{"frame":200,"brush":"intensity","magnitude":0.2,"radius":0.05,"samples":[{"vertex":100}]}]})");
  const std::string scene = src("assets/CesiumMan/CesiumMan.gltf");
  CliRun r = replay("late.json " + scene + " --frames 300 --size 64x36 -o out", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_CONTAINS(r.err,
                  "locshade-replay: warning: late.json: strokes[0].frame: 200 is past the "
                  "shot's last frame 48 (the animation has 49 frames at 24 fps)");
  EXPECT_CONTAINS(r.err,
                  "locshade-replay: warning: --frames: 300 is past the shot's last frame 48");
  const json report = json::parse(testing::readFile(dir / "out" / "report.json"));
  ASSERT_EQ(report.at("warnings").size(), 2u);
  EXPECT_CONTAINS(report["warnings"][0].get<std::string>(), "is held");
  r = replay("late.json " + scene + " --frames 300 --size 64x36 -o strict --strict", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "locshade-replay: error: late.json: strokes[0].frame: 200 is past");
  EXPECT_CONTAINS(r.err, "(--strict makes every warning an error)");
  EXPECT_FALSE(fs::exists(dir / "strict"));  // refused before anything is written
}

// ---- a rerun into a folder of another run's frames -------------------------------

TEST(Cli, RerunIntoAnotherRunsFolderIsRefusedOrOverwritten) {
  const fs::path dir = testing::tempDir();
  const std::string sample =
      src("strokes/cesiumman-animated.json") + " " + src("assets/CesiumMan/CesiumMan.gltf");
  ASSERT_EQ(replay(sample + " --frames 0-9 --size 64x36 -o out -q", dir).code, 0);
  // another chunk of the same shot into the same folder: the first chunk's frames stay
  CliRun r = replay(sample + " --frames 10-12 --size 64x36 -o out -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  json report = json::parse(testing::readFile(dir / "out" / "report.json"));
  EXPECT_EQ(report.at("other_frames_kept").size(), 10u);
  // another shot (other size): refused, naming --overwrite, nothing touched
  r = replay(sample + " --frames 0-2 --size 32x18 -o out", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "-o out: the folder holds 10 frame(s) of another run");
  EXPECT_CONTAINS(r.err, "pass --overwrite");
  EXPECT_TRUE(fs::exists(dir / "out" / "frame.0012.png"));
  r = replay(sample + " --frames 0-2 --size 32x18 -o out --overwrite -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "frame.0012.png"));
  report = json::parse(testing::readFile(dir / "out" / "report.json"));
  EXPECT_EQ(report.at("other_frames_removed").size(), 10u);
  std::size_t frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "out"))
    frames += e.path().extension() == ".png";
  EXPECT_EQ(frames, 3u);  // the folder holds exactly what the report lists
}

// ---- --export x.gltf: JSON and .bin, same offsets -------------------------------

TEST(Cli, ExportAsGltfWritesJsonAndBinWithTheSameOffsets) {
  const fs::path dir = testing::tempDir();
  const std::string sample =
      src("strokes/cesiumman-animated.json") + " " + src("assets/CesiumMan/CesiumMan.gltf");
  ASSERT_EQ(replay(sample + " --frames keys --size 64x36 -o a -q --export a.glb", dir).code, 0);
  ASSERT_EQ(replay(sample + " --frames keys --size 64x36 -o b -q --export 'b c.gltf'", dir).code,
            0);
  EXPECT_EQ(json::parse(testing::readFile(dir / "b c.gltf")).at("buffers")[0].at("uri"),
            "b%20c.bin");
  EXPECT_TRUE(fs::exists(dir / "b c.bin"));
  const auto fromGlb = replay::readEditedOffsets(scene::load(dir / "a.glb"));
  const auto fromGltf = replay::readEditedOffsets(scene::load(dir / "b c.gltf"));
  ASSERT_TRUE(fromGlb && fromGltf);
  EXPECT_EQ(fromGltf->keyframes, fromGlb->keyframes);
  ASSERT_EQ(fromGltf->offsets.size(), fromGlb->offsets.size());
  for (std::size_t i = 0; i < fromGlb->offsets.size(); ++i)
    for (std::size_t k = 0; k < fromGlb->offsets[i].size(); ++k)
      EXPECT_EQ(std::memcmp(fromGltf->offsets[i][k].data(), fromGlb->offsets[i][k].data(),
                            fromGlb->offsets[i][k].size() * sizeof(float)),
                0)
          << "instance " << i << " keyframe " << k;
  const CliRun r = replay(sample + " -o c --export c.obj", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "--export: expected a path ending in .glb");
}

// ---- pick: the sample it prints lands where it says ------------------------------

TEST(Cli, PickedSampleLandsOnTheSameTriangleAndPoint) {
  const fs::path dir = testing::tempDir();
  const std::string scene = src("assets/CesiumMan/CesiumMan.gltf");
  const std::string log = src("strokes/cesiumman-animated.json");
  const CliRun r = replay(
      "pick " + scene + " --log " + log + " --frame 24 --screen 0.52,0.45 --size 320x180 --json",
      dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const json picked = json::parse(r.out);
  ASSERT_TRUE(picked.at("hit").get<bool>());
  EXPECT_EQ(picked.at("target"), "Cesium_Man");
  ASSERT_EQ(picked.at("lights").size(), 1u);
  // the camera and light of the log at frame 24; the offset there is the dark stroke's
  EXPECT_EQ(picked.at("camera").at("source"), "default");
  // Fed back as a {"triangle", "barycentric"} sample, the point is the
  // barycentric blend of the triangle's posed corners (what the replay
  // resolves it to): the fp64 reference pose gives the picked point.
  const json sample = picked.at("sample");
  const std::uint32_t triangle = sample.at("triangle");
  const glm::dvec3 bary(sample["barycentric"][0], sample["barycentric"][1],
                        sample["barycentric"][2]);
  const scene::Scene man = scene::load(testing::asset("CesiumMan/CesiumMan.gltf"));
  const scene::Pose pose = scene::evaluatePose(man, 0, scene::frameTime(24, 24.0));
  const std::vector<glm::dvec3> posed =
      scene::deformReference(man, pose, man.instances[0]).positions;
  const auto& idx = man.primitive(man.instances[0]).indices;
  glm::dvec3 p(0.0);
  for (int c = 0; c < 3; ++c) p += bary[c] * posed[idx[3 * triangle + std::uint32_t(c)]];
  const glm::dvec3 q(picked["position"][0], picked["position"][1], picked["position"][2]);
  const double diagonal = scene::sceneBounds(man, scene::evaluatePose(man, 0, 0.0)).diagonal();
  EXPECT_LE(glm::length(p - q), 1e-6 * diagonal);
  // the human form shows the same triangle and the same sample
  const CliRun again = replay(
      "pick " + scene + " --log " + log + " --frame 24 --screen 0.52,0.45 --size 320x180", dir);
  ASSERT_EQ(again.code, 0);
  EXPECT_CONTAINS(again.out, "triangle " + std::to_string(triangle) + ",");
  EXPECT_CONTAINS(again.out,
                  "sample to paste into a stroke's \"samples\" (with \"target\": \"Cesium_Man\"):");
  const std::string last = again.out.substr(again.out.rfind("\n  ") + 3);
  EXPECT_EQ(json::parse(last), sample) << last;
  const CliRun miss = replay("pick " + scene + " --screen 0.01,0.01 --json", dir);
  ASSERT_EQ(miss.code, 0);
  EXPECT_FALSE(json::parse(miss.out).at("hit").get<bool>());
}

// ---- report.json says what was used -----------------------------------------------

// "x.y.z", digits only. (Not std::regex: GCC 12 at -O1 with ASan warns
// maybe-uninitialized inside <regex>, and the build treats warnings as errors.)
bool isVersionTriple(const std::string& text) {
  int parts = 0;
  std::size_t i = 0;
  while (i <= text.size()) {
    const std::size_t dot = std::min(text.find('.', i), text.size());
    if (dot == i) return false;
    for (std::size_t k = i; k < dot; ++k)
      if (text[k] < '0' || text[k] > '9') return false;
    ++parts;
    i = dot + 1;
  }
  return parts == 3;
}

TEST(Cli, ReportSaysWhatWasUsed) {
  const fs::path dir = testing::tempDir();
  const CliRun r =
      replay(src("strokes/cesiumman-animated.json") + " " + src("assets/CesiumMan/CesiumMan.gltf") +
                 " --frames 0-4 --size 64x36 -o out --export out/e.glb",
             dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const json report = json::parse(testing::readFile(dir / "out" / "report.json"));
  EXPECT_TRUE(isVersionTriple(report.at("device").at("vulkan").get<std::string>()))
      << report["device"];
  const json& s = report.at("settings");
  EXPECT_EQ(s.at("frames"), "0-4");
  EXPECT_EQ(s.at("width"), 64);
  EXPECT_EQ(s.at("view"), "toon");
  EXPECT_EQ(s.at("format"), "png");
  EXPECT_EQ(s.at("background"), "#333333");
  EXPECT_EQ(s.at("export"), "out/e.glb");
  // five frames, one light keyed over time: five view ranges of one frame
  const json& views = report.at("views");
  ASSERT_EQ(views.size(), 5u);
  EXPECT_EQ(views[0].at("frames"), json::array({0, 0}));
  EXPECT_EQ(views[0].at("camera").at("source"), "default");
  EXPECT_EQ(views[0].at("lights")[0].at("source"), "log");
  EXPECT_EQ(views[0].at("lights")[0].at("direction").size(), 3u);
  std::vector<std::string> files;
  for (const auto& f : report.at("files"))
    files.push_back(fs::path(f.get<std::string>()).filename());
  EXPECT_EQ(files,
            (std::vector<std::string>{"frame.0000.png", "frame.0001.png", "frame.0002.png",
                                      "frame.0003.png", "frame.0004.png", "e.glb", "report.json"}));
  // Format 3: every frame figure is a CPU wall named for its step, and the
  // report says so; no GPU-timestamp field is left.
  EXPECT_EQ(report.at("report_format"), 4);
  EXPECT_TRUE(report.at("clocks").contains("frames[].ms"));
  const json& ms = report.at("frames").at(0).at("ms");
  for (const char* step : {"blend", "deform", "raster", "readback", "renderer", "render", "write"})
    EXPECT_TRUE(ms.contains(step)) << step;
  EXPECT_FALSE(ms.contains("deform_gpu"));
  EXPECT_FALSE(ms.contains("terms_gpu"));
}

// ---- sensible first pictures -------------------------------------------------------

// A box three times as tall along Z as along Y, as a Z-up exporter writes it.
fs::path writeZUpBox(const fs::path& dir) {
  std::vector<float> p;
  std::vector<std::uint32_t> idx;
  const float sx = 0.5f, sy = 0.5f, sz = 1.5f;
  for (int i = 0; i < 8; ++i)
    p.insert(p.end(), {i & 1 ? sx : -sx, i & 2 ? sy : -sy, i & 4 ? sz : -sz});
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& f : faces)
    for (int k : {0, 1, 2, 0, 2, 3}) idx.push_back(static_cast<std::uint32_t>(f[k]));
  testing::GltfBuilder b;
  b.addAccessor(p, testing::kFloat, "VEC3", 8);
  b.doc()["accessors"].back()["min"] = {-sx, -sy, -sz};
  b.doc()["accessors"].back()["max"] = {sx, sy, sz};
  b.addAccessor(idx, testing::kUInt, "SCALAR", idx.size());
  b.doc()["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}};
  b.doc()["nodes"] = {{{"mesh", 0}, {"name", "tall"}}};
  b.doc()["scenes"] = {{{"nodes", {0}}}};
  b.doc()["scene"] = 0;
  return testing::writeGltf(dir, b.gltf(), "tall.gltf");
}

TEST(Cli, FirstPicturesAreOpaqueFramedFromTheFrontAndQuietKeepsTheProfile) {
  const fs::path dir = testing::tempDir();
  const fs::path box = writeZUpBox(dir);
  write(dir / "empty.json", R"({"locshade":1,"strokes":[]})");
  CliRun r = replay("empty.json tall.gltf --size 64x36 -o z", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.starts_with("device: ")) << r.out;  // the device line comes first
  json camera = json::parse(testing::readFile(dir / "z" / "report.json"))["views"][0]["camera"];
  EXPECT_EQ(camera.at("up_axis"), "z");
  EXPECT_EQ(camera.at("up"), json::array({0.0, 0.0, 1.0}));
  EXPECT_LT(camera["eye"][1].get<double>(), -1.0);  // in front (-Y), not above
  EXPECT_NEAR(camera["eye"][2].get<double>(), 0.0, 1e-12);
  // --up y gives the spec's default (looking along -Z from above the box)
  r = replay("empty.json tall.gltf --size 64x36 -o y --up y -q", dir);
  camera = json::parse(testing::readFile(dir / "y" / "report.json"))["views"][0]["camera"];
  EXPECT_GT(camera["eye"][2].get<double>(), 1.5);
  // an opaque #333333 background by default, transparent on request
  for (const auto& [folder, extra, alpha] :
       {std::tuple{"z", "", 255}, std::tuple{"t", " --background transparent -q", 0}}) {
    if (*extra) {
      ASSERT_EQ(replay(std::string("empty.json tall.gltf --size 64x36 -o t") + extra, dir).code, 0);
    }
    OIIO::ImageBuf image((dir / folder / "frame.0000.png").string());
    std::vector<unsigned char> px(4);
    image.get_pixels(OIIO::ROI(0, 1, 0, 1, 0, 1, 0, 4), OIIO::TypeDesc::UINT8, px.data());
    EXPECT_EQ(px[3], alpha) << folder;
    if (alpha) {
      EXPECT_EQ(px[0], 0x33);
    }
  }
  // -q silences progress and the summary, not the profile asked for
  r = replay(src("strokes/lee-shade-below-eye.json") + " " +
                 src("assets/LeePerrySmith/LeePerrySmith.glb") + " --size 64x36 -o q -q --profile",
             dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_CONTAINS(r.out, "frac_C_ok");
  EXPECT_EQ(r.out.find("device:"), std::string::npos);
}

// ---- the README's "Bring your own asset" walk-through, pasted as it is ----------

TEST(Cli, ReadmeWalkthroughRunsAsWritten) {
  const std::string readme = testing::readFile(testing::sourceDir() / "README.md");
  const std::size_t start = readme.find("\n## Bring your own asset\n");
  ASSERT_NE(start, std::string::npos) << "README.md has no \"Bring your own asset\" section";
  const std::size_t end = readme.find("\n## ", start + 5);
  const std::string section = readme.substr(start, end - start);
  std::string script = "set -e\n";
  for (std::size_t at = section.find("```sh\n"); at != std::string::npos;
       at = section.find("```sh\n", at)) {
    const std::size_t body = at + 6, close = section.find("```\n", body);
    script += section.substr(body, close - body);
    at = close + 4;
  }
  // info, render, pick, a log, replay, export: each step is there.
  for (const char* step : {"locshade-replay info ", "locshade-replay pick ", "cat > my-fox.json",
                           "--view before-after", "--export my-fox.glb"})
    EXPECT_CONTAINS(script, step);
  const fs::path dir = testing::tempDir();
  const fs::path clone = cloneLike(dir);
  fs::create_directories(clone / "build" / "cli");
  if (!fs::exists(clone / "build" / "cli" / "locshade-replay"))
    fs::create_symlink(LOCSHADE_REPLAY_BINARY, clone / "build" / "cli" / "locshade-replay");
  write(clone / "walkthrough.sh", script);
  const std::string command = "cd '" + clone.string() + "' && bash walkthrough.sh >out.txt 2>&1";
  const int status = std::system(command.c_str());
  const std::string out = testing::readFile(clone / "out.txt");
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << script << "\n---\n" << out;
  EXPECT_CONTAINS(out, "1728 vertices, 576 triangles, skinned, normals computed");  // info
  EXPECT_TRUE(fs::exists(clone / "my-fox-before" / "frame.0000.png"));
  EXPECT_TRUE(fs::exists(clone / "my-fox-after" / "frame.0000.png"));
  EXPECT_TRUE(fs::exists(clone / "my-fox.glb"));
  EXPECT_TRUE(fs::exists(clone / "my-fox-frames" / "frame.0082.png"));  // the whole clip
  EXPECT_CONTAINS(out, "my-fox.glb");  // the summary names the export
  // the samples pasted in the log are the ones pick printed, in order
  const json log = json::parse(testing::readFile(clone / "my-fox.json"));
  const json& samples = log.at("strokes")[0].at("samples");
  std::vector<json> printed;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t at = line.find("{\"triangle\"");
    if (at == std::string::npos || printed.size() == samples.size()) continue;
    std::string text = line.substr(at);
    while (!text.empty() && (text.back() == ',' || text.back() == ']')) text.pop_back();
    printed.push_back(json::parse(text));
  }
  ASSERT_EQ(printed.size(), samples.size()) << out;
  for (std::size_t i = 0; i < samples.size(); ++i) EXPECT_EQ(printed[i], samples[i]) << i;
  EXPECT_CONTAINS(out, "frac_C_ok");
  // the stroke's points end lit: checked by the replay, and by pick afterwards
  const json report = json::parse(testing::readFile(clone / "my-fox-after" / "report.json"));
  const json& stroke = report.at("strokes")[0];
  EXPECT_EQ(stroke.at("samples_checked"), samples.size());
  EXPECT_EQ(stroke.at("samples_wrong"), 0);
  EXPECT_TRUE(report.at("warnings").empty()) << report.at("warnings");
  const CliRun after = replay(
      "pick assets/Fox/Fox.glb --log my-fox.json --screen \"0.46,0.38 "
      "0.48,0.38 0.50,0.38 0.52,0.38 0.54,0.38\" --json",
      clone);
  ASSERT_EQ(after.code, 0) << after.err;
  const json points = json::parse(after.out).at("points");
  ASSERT_EQ(points.size(), 5u);
  for (const json& p : points) EXPECT_TRUE(p.at("lights")[0].at("lit").get<bool>()) << p;
}

}  // namespace
}  // namespace locshade
