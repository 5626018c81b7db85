// locshade-replay compare as a CI job runs it: real replays made here with
// the real binary, then compared. The same run twice passes; a driver's
// noise within tolerance passes; a real change (one stroke's radius) fails
// with exit 3, the frame named and a diff image; missing and foreign frames,
// another size, another shot and (under --strict) another driver are
// refused with exit 2; the JUnit file validates against the Jenkins schema;
// every `compare --help` example runs from a clone.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/image.h"
#include "io/png_read.h"
#include "testing/assets.h"
#include "testing/cli.h"

namespace locshade {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using testing::CliRun;

// Runs `[env] locshade-replay <args>` in `cwd` (a shell command line: quote paths).
CliRun replay(const std::string& args, const fs::path& cwd, const std::string& env = "") {
  return testing::runCli(LOCSHADE_REPLAY_BINARY, args, cwd, env);
}

std::string src(const std::string& relative) {
  return "'" + (testing::sourceDir() / relative).string() + "'";
}

bool junitValidates(const fs::path& file, std::string& log) {
  const fs::path out = file.parent_path() / "xmllint.log";
  const std::string command = "xmllint --noout --schema " + src("tests/compare/junit-10.xsd") +
                              " '" + file.string() + "' >'" + out.string() + "' 2>&1";
  const bool ok = std::system(command.c_str()) == 0;
  log = testing::readFile(out);
  return ok;
}

// A shot replayed into dir (toon) and dir/classes, as scripts/replay-shots.sh
// lays it out.
void replayShot(const std::string& log, const std::string& scene, const std::string& options,
                const fs::path& dir) {
  fs::create_directories(dir.parent_path());
  for (const std::string view : {"toon", "classes"}) {
    const fs::path out = view == "toon" ? dir : dir / "classes";
    const CliRun r = replay(log + " " + scene + " " + options + " --view " + view + " -o '" +
                                out.string() + "' -q --overwrite",
                            dir.parent_path());
    ASSERT_EQ(r.code, 0) << r.err;
  }
}

const std::string kWalk =
    src("strokes/cesiumman-animated.json") + " " + src("assets/CesiumMan/CesiumMan.gltf");
const std::string kWalkOptions = "--frames 0-24:12 --size 320x180";

// Goldens of the walk cycle, made once for the suite.
class CliCompare : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(testing::tempDir() / "suite");
    fs::create_directories(*root_ / "goldens");
    replayShot(kWalk, "", kWalkOptions, *root_ / "goldens" / "walk");
  }
  static void TearDownTestSuite() {
    delete root_;
    root_ = nullptr;
  }
  static fs::path goldens() { return *root_ / "goldens"; }
  static fs::path* root_;
};
fs::path* CliCompare::root_ = nullptr;

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

TEST_F(CliCompare, TheSameRunTwicePasses) {
  const fs::path dir = testing::tempDir();
  replayShot(kWalk, "", kWalkOptions, dir / "run" / "walk");
  const CliRun r = replay("compare " + q(goldens()) + " run -o out", dir);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_CONTAINS(r.err, "locshade-replay compare: all 3 frame(s) of 1 shot(s) match the goldens");
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one summary line: " << r.err;
  std::string log;
  EXPECT_TRUE(junitValidates(dir / "out" / "junit.xml", log)) << log;
  const json summary = json::parse(testing::readFile(dir / "out" / "summary.json"));
  EXPECT_TRUE(summary["passed"].get<bool>());
  EXPECT_TRUE(summary["shots"][0]["classes"].get<bool>());
  EXPECT_TRUE(summary["shots"][0]["results"][1]["identical"].get<bool>());
}

// Noise of the kind another CPU's llvmpipe makes: one level off on a third
// of the covered pixels of every frame (thresholds.h), re-encoded as PNG.
TEST_F(CliCompare, DriverNoiseWithinToleranceStillPasses) {
  const fs::path dir = testing::tempDir();
  replayShot(kWalk, "", kWalkOptions, dir / "run" / "walk");
  std::size_t touched = 0;
  for (const auto& entry : fs::directory_iterator(dir / "run" / "walk")) {
    if (entry.path().extension() != ".png") continue;
    io::Rgba8Image image = io::readPng(entry.path());
    for (std::size_t i = 0; i < image.pixels.size(); i += 4 * 3)
      if (image.pixels[i] != 0x33 && image.pixels[i] > 0) {
        --image.pixels[i];
        ++touched;
      }
    io::writeImage(entry.path(), image.view());
  }
  ASSERT_GT(touched, 1000u);
  const CliRun r = replay("compare " + q(goldens()) + " run -o out", dir);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  const json summary = json::parse(testing::readFile(dir / "out" / "summary.json"));
  EXPECT_FALSE(summary["shots"][0]["results"][0]["identical"].get<bool>());
  EXPECT_EQ(summary["shots"][0]["results"][0]["max_channel_difference"], 1);
}

TEST_F(CliCompare, ARealChangeFailsWithItsFramesNamedAndDiffImages) {
  const fs::path dir = testing::tempDir();
  // The studio's edit: the first stroke's radius 0.045 -> 0.06, same file name.
  std::string log = testing::readFile(testing::sourceDir() / "strokes" / "cesiumman-animated.json");
  const std::string from = R"("brush":"light","radius":0.045,)";
  ASSERT_NE(log.find(from), std::string::npos);
  log.replace(log.find(from), from.size(), R"("brush":"light","radius":0.06,)");
  fs::create_directories(dir / "edited");
  std::ofstream(dir / "edited" / "cesiumman-animated.json") << log;
  replayShot(
      q(dir / "edited" / "cesiumman-animated.json") + " " + src("assets/CesiumMan/CesiumMan.gltf"),
      "", kWalkOptions, dir / "run" / "walk");
  const CliRun r = replay("compare " + q(goldens()) + " run -o out --attachment-base .", dir,
                          "GITHUB_ACTIONS=true");
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_CONTAINS(r.out, "note: walk: the stroke log changed since the goldens");
  EXPECT_CONTAINS(r.err, "frame(s) differ from the goldens (walk: 0");
  const json summary = json::parse(testing::readFile(dir / "out" / "summary.json"));
  ASSERT_FALSE(summary["diff_images"].empty());
  for (const json& frame : summary["shots"][0]["results"]) {
    if (frame["passed"].get<bool>()) continue;
    const int number = frame["frame"];
    EXPECT_CONTAINS(r.out, "FAIL walk frame " + std::to_string(number) + ":");
    EXPECT_CONTAINS(r.out, "::error title=walk frame " + std::to_string(number) + "::");
    const fs::path diff = dir / "out" / frame["diff_image"].get<std::string>();
    EXPECT_TRUE(fs::exists(diff)) << diff;
    const io::Rgba8Image image = io::readPng(diff);
    EXPECT_GT(image.width, image.height);  // four panels side by side
    EXPECT_GT(frame["classes"]["changed_share"].get<double>(), 0.0005);
  }
  const std::string junit = testing::readFile(dir / "out" / "junit.xml");
  EXPECT_CONTAINS(junit, "[[ATTACHMENT|out/walk/diff.0000.png]]");
  EXPECT_CONTAINS(junit, "(after the stroke log changed)");
  std::string xmllint;
  EXPECT_TRUE(junitValidates(dir / "out" / "junit.xml", xmllint)) << xmllint;
}

TEST_F(CliCompare, RefusesWhatCannotBeComparedWithExit2) {
  const fs::path dir = testing::tempDir();
  replayShot(kWalk, "", "--frames 0-12:12 --size 320x180", dir / "missing" / "walk");
  replayShot(kWalk, "", "--frames 0-36:12 --size 320x180", dir / "foreign" / "walk");
  replayShot(kWalk, "", "--frames 0-24:12 --size 160x90", dir / "smaller" / "walk");
  replayShot(
      src("strokes/lee-shade-below-eye.json") + " " + src("assets/LeePerrySmith/LeePerrySmith.glb"),
      "", kWalkOptions, dir / "other" / "walk");
  const std::pair<std::string, std::string> cases[] = {
      {"missing", "the run has no frame 24 of the goldens"},
      {"foreign", "the run has frame 36 that the goldens do not (foreign frames"},
      {"smaller", "size 320x180 against 160x90"},
      {"other",
       "are of different shots: the goldens replay cesiumman-animated.json, the run "
       "lee-shade-below-eye.json"},
  };
  for (const auto& [run, message] : cases) {
    const CliRun r = replay("compare " + q(goldens()) + " " + run + " -o out-" + run, dir);
    EXPECT_EQ(r.code, 2) << run << ": " << r.err;
    EXPECT_CONTAINS(r.err, "locshade-replay: error: ");
    EXPECT_CONTAINS(r.err, message);
    EXPECT_FALSE(fs::exists(dir / ("out-" + run))) << "a refused compare wrote its reports";
  }
  const CliRun usage = replay("compare " + q(goldens()) + " missing --tolerence 3", dir);
  EXPECT_EQ(usage.code, 2);
  EXPECT_CONTAINS(usage.err, "unknown option --tolerence (did you mean --tolerance?)");
  const CliRun absent = replay("compare " + q(goldens()) + " nowhere", dir);
  EXPECT_EQ(absent.code, 2);
  EXPECT_CONTAINS(absent.err, "nowhere");
}

TEST_F(CliCompare, AnotherDriverIsSaidAndRefusedUnderStrict) {
  const fs::path dir = testing::tempDir();
  replayShot(kWalk, "", kWalkOptions, dir / "run" / "walk");
  for (const fs::path& report :
       {dir / "run" / "walk" / "report.json", dir / "run" / "walk" / "classes" / "report.json"}) {
    json j = json::parse(testing::readFile(report));
    j["device"]["driver_info"] = "Mesa 99.0.0 (LLVM 99.0.0)";
    std::ofstream(report) << j.dump(2);
  }
  const CliRun r = replay("compare " + q(goldens()) + " run -o out", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_CONTAINS(r.out, "Mesa 99.0.0 (LLVM 99.0.0)': the cross-driver thresholds apply");
  const CliRun strict = replay("compare " + q(goldens()) + " run -o strict --strict", dir);
  EXPECT_EQ(strict.code, 2);
  EXPECT_CONTAINS(strict.err, "refused under --strict");
  const CliRun quiet = replay("compare " + q(goldens()) + " run -o out -q", dir);
  EXPECT_EQ(quiet.code, 0);
  EXPECT_EQ(quiet.out, "");
  EXPECT_CONTAINS(quiet.err, "match the goldens");
}

// Every `compare --help` example, in order, from a folder laid out as a
// clone (strokes/ and assets/ linked to the source tree).
TEST(CliCompareHelp, EveryExampleRunsFromAClone) {
  const fs::path clone = testing::tempDir() / "clone";
  fs::create_directories(clone);
  for (const char* name : {"strokes", "assets"})
    fs::create_directory_symlink(testing::sourceDir() / name, clone / name);
  const CliRun help = replay("compare --help", clone);
  ASSERT_EQ(help.code, 0) << help.err;
  std::vector<std::string> examples;
  std::istringstream lines(help.out);
  for (std::string line; std::getline(lines, line);)
    if (line.starts_with("    locshade-replay ")) examples.push_back(line.substr(20));
  ASSERT_EQ(examples.size(), 5u) << help.out;
  for (const std::string& example : examples) {
    const CliRun r = replay(example, clone);
    EXPECT_EQ(r.code, 0) << "locshade-replay " << example << "\n" << r.err;
  }
  std::string log;
  EXPECT_TRUE(junitValidates(clone / "locshade-compare" / "junit.xml", log)) << log;
}

}  // namespace
}  // namespace locshade
