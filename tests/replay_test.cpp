// locshade-replay end to end: the sample logs against goldens, determinism,
// render-farm chunks, refusal before output, and the CLI's exit codes.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

#include "error.h"
#include "replay/replay.h"
#include "testing/assets.h"
#include "testing/golden.h"
#include "testing/gpu.h"

namespace locshade::replay {
namespace {

ReplayOptions sampleOptions(const std::string& log, const std::string& asset,
                            const std::filesystem::path& out) {
  ReplayOptions o;
  o.strokes = testing::sourceDir() / "strokes" / log;
  o.scene = testing::asset(asset);
  o.outDir = out;
  o.width = 320;
  o.height = 180;
  o.validation = testing::validationFromEnvironment();
  return o;
}

std::string driverOf(const ReplayResult& r) {
  return r.device.driverName + " " + r.device.driverInfo;
}

// Runs a replay and fails the test on any validation message.
ReplayResult replayClean(const ReplayOptions& o) {
  ReplayResult r = runReplay(o);
  EXPECT_TRUE(r.validationMessages.empty())
      << r.validationMessages.size()
      << " validation message(s), first: " << r.validationMessages.front();
  return r;
}

struct Sample {
  std::string log;
  std::string asset;
  std::string frames;
};

const std::vector<Sample> kSamples = {
    {"lee-shade-below-eye.json", "LeePerrySmith/LeePerrySmith.glb", "0"},
    {"lee-remove-dark.json", "LeePerrySmith/LeePerrySmith.glb", "0"},
    {"lee-remove-highlight.json", "LeePerrySmith/LeePerrySmith.glb", "0"},
    {"lee-light-region.json", "LeePerrySmith/LeePerrySmith.glb", "0"},
    {"lee-smooth-boundary.json", "LeePerrySmith/LeePerrySmith.glb", "0"},
    {"cesiumman-animated.json", "CesiumMan/CesiumMan.gltf", "0-24:12"},
};

// Each sample log replays, and its frames match the goldens (thresholds in
// testing/golden.h).
TEST(ReplayTest, SampleLogsMatchGoldens) {
  for (const Sample& s : kSamples) {
    const auto out = testing::tempDir() / s.log;
    ReplayOptions o = sampleOptions(s.log, s.asset, out);
    o.frames = parseFrames(s.frames);
    const ReplayResult r = replayClean(o);
    ASSERT_FALSE(r.strokes.empty()) << s.log;
    for (const FrameRecord& f : r.frames) {
      const auto path = out / frameFileName(f.frame, ImageFormat::Png);
      const io::Rgba8Image image = io::readPng(path);
      const std::string name =
          "replay-" + s.log.substr(0, s.log.size() - 5) + "-" + std::to_string(f.frame);
      testing::compareGolden(name, image.view(), driverOf(r));
    }
    EXPECT_TRUE(std::filesystem::exists(out / "report.json"));
  }
}

// Same log, same machine: byte-identical frames and reports' stroke results.
TEST(ReplayTest, TwoReplaysAreByteIdentical) {
  const auto a = testing::tempDir() / "a";
  const auto b = testing::tempDir() / "b";
  ReplayOptions oa = sampleOptions("cesiumman-animated.json", "CesiumMan/CesiumMan.gltf", a);
  oa.frames = parseFrames("0-30:5");
  ReplayOptions ob = oa;
  ob.outDir = b;
  const ReplayResult ra = replayClean(oa);
  const ReplayResult rb = replayClean(ob);
  ASSERT_EQ(ra.frames.size(), 7u);
  for (const FrameRecord& f : ra.frames) {
    const std::string name = frameFileName(f.frame, ImageFormat::Png);
    EXPECT_EQ(testing::readFile(a / name), testing::readFile(b / name)) << name;
  }
  for (std::size_t i = 0; i < ra.strokes.size(); ++i) {
    EXPECT_EQ(ra.strokes[i].residual, rb.strokes[i].residual);
    EXPECT_EQ(ra.strokes[i].constraints, rb.strokes[i].constraints);
  }
}

// Two render-farm chunks give exactly the frames of one run.
TEST(ReplayTest, ChunksEqualOneRun) {
  const auto whole = testing::tempDir() / "whole";
  const auto chunks = testing::tempDir() / "chunks";
  ReplayOptions o = sampleOptions("cesiumman-animated.json", "CesiumMan/CesiumMan.gltf", whole);
  o.frames = parseFrames("20-27");
  replayClean(o);
  o.outDir = chunks;
  o.frames = parseFrames("20-23");
  replayClean(o);
  o.frames = parseFrames("24-27");
  replayClean(o);
  for (int f = 20; f <= 27; ++f) {
    const std::string name = frameFileName(f, ImageFormat::Png);
    ASSERT_TRUE(std::filesystem::exists(chunks / name)) << name;
    EXPECT_EQ(testing::readFile(whole / name), testing::readFile(chunks / name)) << name;
  }
}

// A frame whose pose, camera, lights and offsets equal the previous frame's
// is copied, not rendered: past the walk's end (frame 48) the pose is held.
TEST(ReplayTest, HeldFramesAreReusedNotRerendered) {
  const auto out = testing::tempDir() / "held";
  ReplayOptions o = sampleOptions("cesiumman-animated.json", "CesiumMan/CesiumMan.gltf", out);
  o.frames = parseFrames("46-52");
  const ReplayResult r = replayClean(o);
  ASSERT_EQ(r.frames.size(), 7u);
  for (const FrameRecord& f : r.frames) EXPECT_EQ(f.reused, f.frame > 48) << "frame " << f.frame;
  EXPECT_EQ(testing::readFile(out / frameFileName(48, ImageFormat::Png)),
            testing::readFile(out / frameFileName(52, ImageFormat::Png)));
}

// An invalid log is refused before anything is written.
TEST(ReplayTest, InvalidInputWritesNothing) {
  const auto dir = testing::tempDir();
  const auto log = dir / "bad.json";
  std::ofstream(log)
      << R"({"locshade":1,"strokes":[{"frame":0,"brush":"dark","radius":-1,"samples":[[0,0,0]]}]})";
  ReplayOptions o;
  o.strokes = log;
  o.scene = testing::asset("static/spot.glb");
  o.outDir = dir / "out";
  try {
    runReplay(o);
    ADD_FAILURE() << "accepted a negative radius";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::InvalidInput);
    EXPECT_NE(std::string(e.what()).find("strokes[0].radius"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(o.outDir));
}

int runCli(const std::string& args) {
  const std::string command = std::string(LOCSHADE_REPLAY_BINARY) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Exit codes: 0 success, 2 invalid input or usage.
TEST(ReplayTest, CliExitCodes) {
  const auto dir = testing::tempDir();
  const std::string strokes =
      (testing::sourceDir() / "strokes" / "lee-shade-below-eye.json").string();
  const std::string scene = testing::asset("LeePerrySmith/LeePerrySmith.glb").string();
  EXPECT_EQ(runCli("--help"), 0);
  EXPECT_EQ(runCli("--version"), 0);
  EXPECT_EQ(runCli(strokes + " " + scene + " -q --size 64x36 -o " + (dir / "ok").string()), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "ok" / "frame.0000.png"));
  EXPECT_EQ(runCli(strokes), 2);                                  // missing argument
  EXPECT_EQ(runCli(strokes + " " + scene + " --size 0x5"), 2);    // bad size
  EXPECT_EQ(runCli(strokes + " " + scene + " --frames 9-3"), 2);  // bad range
  EXPECT_EQ(runCli(strokes + " " + scene + " --view nope"), 2);   // bad view
  EXPECT_EQ(runCli(scene + " " + scene), 2);                      // a GLB is no stroke log
}

}  // namespace
}  // namespace locshade::replay
