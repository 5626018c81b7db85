// locshade-replay against hostile input, as a user or an attacker runs it:
// a small file that declares
// gigabytes is refused by the memory budget before it is decoded (the child's
// peak resident memory is measured), a shot too long to render by default
// is refused with a message naming --frames, an export never overwrites an
// input, a long log is announced, and names reach the terminal escaped.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>

#include "testing/assets.h"
#include "testing/cli.h"
#include "testing/gltf_builder.h"

namespace locshade {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::GltfBuilder;

using testing::CliRun;

CliRun replay(const std::string& args, const fs::path& cwd) {
  return testing::runCli(LOCSHADE_REPLAY_BINARY, args, cwd);
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

constexpr const char* kEmptyLog = R"({"locshade": 1, "strokes": []})";

// 700 bytes of glTF: a POSITION accessor with no bufferView (zeros) of 44.7
// million vertices, just under the decode cap, and a sparse part. It took
// 6.0 GB of resident memory for 17 s and exited 0; now the estimate of what
// the session builds from it (session/memory.h) refuses it first.
TEST(CliHostile, SmallFileDeclaringGigabytesIsRefusedByTheMemoryBudget) {
  const fs::path dir = testing::tempDir();
  const std::string text = testing::zeroPositions(44'739'240).dump();
  ASSERT_LT(text.size(), 1000u);
  write(dir / "zeros.gltf", text);
  write(dir / "log.json", kEmptyLog);
  const CliRun r = replay("log.json zeros.gltf -o out", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_CONTAINS(r.err,
                  "zeros.gltf: meshes[0].primitives[0].attributes.POSITION (accessors[0]): "
                  "44739240 vertices and 14913080 triangles (1 instance(s)); the scene would "
                  "need about ");
  EXPECT_CONTAINS(r.err, ", over --max-memory 4 GiB (estimated from the sizes the file declares");
  EXPECT_LT(r.peakMiB, 1024) << "MiB peak resident memory of the refused run";
  EXPECT_FALSE(fs::exists(dir / "out" / "report.json"));
  // A budget set lower refuses a real scene the same way, by name.
  const CliRun small =
      replay("log.json '" + testing::asset("LeePerrySmith/LeePerrySmith.glb").string() +
                 "' -o out2 --max-memory 64MiB",
             dir);
  EXPECT_EQ(small.code, 2) << small.err;
  EXPECT_CONTAINS(small.err, "over --max-memory 64 MiB");
  const CliRun bad = replay("log.json zeros.gltf --max-memory lots", dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_CONTAINS(bad.err,
                  "--max-memory: expected a size such as 4GiB, 512MiB or 8G, got \"lots\"");
}

// A 1 KB glTF with a 27-hour animation: the default --frames all would
// render 2.3 million frames. Refused by name; an explicit range renders.
TEST(CliHostile, ShotTooLongForTheDefaultFramesNamesFrames) {
  const fs::path dir = testing::tempDir();
  GltfBuilder b = testing::triangleBuilder();
  b.addTranslationAnimation({0.0f, 97'200.0f}, {0, 0, 0, 0, 1, 0});
  write(dir / "long.gltf", b.gltf().dump());
  write(dir / "log.json", kEmptyLog);
  const CliRun r = replay("log.json long.gltf -o out", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_CONTAINS(r.err,
                  "--frames: not given, and the shot has 2332801 frames (animation 0 at 24 fps), "
                  "more than the 100000 a run renders by default: give --frames all");
  EXPECT_FALSE(fs::exists(dir / "out"));
  const CliRun one = replay("log.json long.gltf -o out --frames 5 --size 64x36 -q", dir);
  EXPECT_EQ(one.code, 0) << one.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "frame.0005.png"));
  // An animation past kMaxFrame frames, or an fps that makes one, is refused
  // before any frame count becomes an int.
  write(dir / "fps.json", R"({"locshade": 1, "fps": 1e30, "strokes": []})");
  const CliRun fps = replay("fps.json long.gltf -o out --frames 0", dir);
  EXPECT_EQ(fps.code, 2) << fps.err;
  EXPECT_CONTAINS(fps.err,
                  "animation: 0 lasts 97200 s, 9.72e+34 frames at fps 1e+30, past the "
                  "10000001 frames a shot may have");
}

// An export named like the scene overwrote it; like the log, it would have
// replaced the log. Existing files that are not exports need --overwrite.
TEST(CliHostile, ExportNeverOverwritesAnInputOrAStrangersFile) {
  const fs::path dir = testing::tempDir();
  write(dir / "scene.gltf", testing::triangleBuilder().gltf().dump());
  write(dir / "log.json", kEmptyLog);
  const std::string before = testing::readFile(dir / "scene.gltf");
  const CliRun scene = replay("log.json scene.gltf -o out --export scene.gltf --overwrite", dir);
  EXPECT_EQ(scene.code, 2) << scene.err;
  EXPECT_CONTAINS(scene.err,
                  "--export \"scene.gltf\": is the scene (\"scene.gltf\"): an export "
                  "never overwrites an input");
  EXPECT_EQ(testing::readFile(dir / "scene.gltf"), before);
  write(dir / "log.glb", kEmptyLog);
  const CliRun log = replay("log.glb scene.gltf -o out --export ./log.glb", dir);
  EXPECT_EQ(log.code, 2) << log.err;
  EXPECT_CONTAINS(log.err, "is the stroke log");
  write(dir / "notes.glb", "my notes");
  const CliRun stranger = replay("log.json scene.gltf -o out --export notes.glb", dir);
  EXPECT_EQ(stranger.code, 2) << stranger.err;
  EXPECT_CONTAINS(stranger.err,
                  "--export \"notes.glb\": the file exists and is not a locshade "
                  "export (no extras.locshade); pass --overwrite");
  EXPECT_EQ(testing::readFile(dir / "notes.glb"), "my notes");
  // An earlier export is replaced without asking; a stranger's with --overwrite.
  EXPECT_EQ(replay("log.json scene.gltf -o out -q --size 64x36 --export e.glb", dir).code, 0);
  EXPECT_EQ(replay("log.json scene.gltf -o out -q --size 64x36 --export e.glb", dir).code, 0);
  EXPECT_EQ(
      replay("log.json scene.gltf -o out -q --size 64x36 --export notes.glb --overwrite", dir).code,
      0);
  EXPECT_NE(testing::readFile(dir / "notes.glb"), "my notes");
}

// A log at the stroke cap replays in minutes; a long one is announced with
// its count before the first stroke, and its progress shown.
TEST(CliHostile, LongLogIsAnnouncedWithItsProgress) {
  const fs::path dir = testing::tempDir();
  write(dir / "scene.gltf", testing::triangleBuilder().gltf().dump());
  json strokes = json::array();
  for (int i = 0; i < 1000; ++i)
    strokes.push_back({{"frame", 0},
                       {"brush", "intensity"},
                       {"magnitude", 0.001},
                       {"radius", 0.1},
                       {"samples", {{{"vertex", 0}}}}});
  write(dir / "long.json", json{{"locshade", 1}, {"strokes", strokes}}.dump());
  const CliRun r = replay("long.json scene.gltf -o out --size 64x36", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_CONTAINS(r.err, "applying 1000 strokes before the first frame\n");
  EXPECT_CONTAINS(r.err, "stroke 100/1000\n");
  EXPECT_CONTAINS(r.err, "stroke 1000/1000\n");
}

// A stroke's target with an escape sequence that retitles the window and
// clears the screen, 100 KB long, and a glTF node name that does the same.
TEST(CliHostile, NamesReachTheTerminalQuotedEscapedAndCut) {
  const fs::path dir = testing::tempDir();
  json doc = testing::triangleBuilder().gltf();
  doc["nodes"][0]["name"] = "\x1b]0;node\x07\x1b[2J";
  write(dir / "scene.gltf", doc.dump());
  json log = {{"locshade", 1},
              {"strokes",
               {{{"frame", 0},
                 {"brush", "intensity"},
                 {"magnitude", 0.1},
                 {"radius", 0.1},
                 {"target", "\x1b]0;owned\x07\x1b[2J" + std::string(100'000, 'x')},
                 {"samples", {{{"vertex", 0}}}}}}}};
  write(dir / "log.json", log.dump());
  const CliRun r = replay("log.json scene.gltf -o out", dir);
  EXPECT_EQ(r.code, 2) << r.err.substr(0, 500);
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err.substr(0, 500);
  EXPECT_EQ(r.err.find('\x07'), std::string::npos);
  EXPECT_LT(r.err.size(), 600u) << r.err.substr(0, 600);
  EXPECT_CONTAINS(r.err, R"(strokes[0].target: no node or mesh named "\x1b]0;owned\x07\x1b[2Jxxx)");
  EXPECT_CONTAINS(r.err, R"(..." (100014 characters) (the scene has "\x1b]0;node\x07\x1b[2J"))");
}

}  // namespace
}  // namespace locshade
