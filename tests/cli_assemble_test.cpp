// A render-farm split as a farm runs it: locshade-replay (the real binary)
// rendering chunks (--chunk) into one folder, then `locshade-replay assemble`.
// Chunked and assembled equals one run of the whole shot byte for byte (frames
// and export) and record for record (strokes, frames, views); a retried chunk
// writes the same bytes; assemble refuses missing, unreported and foreign
// frames and a folder of two shots, naming them, and writes nothing then; a
// chunk killed mid-frame leaves no partial file; bad chunk arguments and a
// missing input fail before any frame.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "replay/assemble.h"
#include "replay/output_folder.h"
#include "testing/assets.h"
#include "testing/cli.h"
#include "testing/gpu.h"

namespace locshade {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using testing::CliRun;

// Runs `locshade-replay <args>` in `cwd` (a shell command line).
CliRun replay(const std::string& args, const fs::path& cwd) {
  return testing::runCli(LOCSHADE_REPLAY_BINARY, args, cwd);
}

// The sample shot's log and scene, quoted for a command line.
std::string sample() {
  return "'" + (testing::sourceDir() / "strokes" / "cesiumman-animated.json").string() + "' '" +
         testing::asset("CesiumMan/CesiumMan.gltf").string() + "'";
}

// One chunk of the sample at 160x90 into `dir`; must succeed.
void renderChunk(const std::string& frames, const fs::path& dir,
                 const std::string& size = "160x90") {
  const CliRun r = replay(sample() + " --frames " + frames + " --size " + size +
                              " --chunk -q -o '" + dir.string() + "'",
                          dir.parent_path());
  ASSERT_EQ(r.code, 0) << frames << "\n" << r.err;
}

std::map<std::string, std::string> framesIn(const fs::path& dir) {
  std::map<std::string, std::string> frames;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (replay::isFrameFileName(e.path().filename().string()))
      frames[e.path().filename().string()] = testing::readFile(e.path());
  return frames;
}

json readJson(const fs::path& path) {
  return json::parse(testing::readFile(path));
}

json withoutTimings(json strokes) {
  for (json& s : strokes) s.erase("ms");
  return strokes;
}

std::vector<std::string> temporariesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (e.path().filename().string().starts_with(".tmp-"))
      names.push_back(e.path().filename().string());
  return names;
}

// The CLI takes no validation setting: the core run covers these tests.
bool onlyCore() {
  const gpu::Validation v = testing::validationFromEnvironment();
  return v != gpu::Validation::Synchronization && v != gpu::Validation::GpuAssisted;
}

TEST(AssembleNames, ChunkReportsAreNamedByTheirRange) {
  EXPECT_EQ(replay::chunkReportFileName(0, 49, 1), "report.0000-0049.json");
  EXPECT_EQ(replay::chunkReportFileName(7, 7, 1), "report.0007.json");
  EXPECT_EQ(replay::chunkReportFileName(0, 98, 2), "report.0000-0098-step2.json");
  EXPECT_EQ(replay::chunkReportFileName(9990, 10010, 1), "report.9990-10010.json");
  for (const char* name : {"report.0000-0049.json", "report.0007.json",
                           "report.0000-0098-step2.json", "report.9990-10010.json"})
    EXPECT_TRUE(replay::isChunkReportFileName(name)) << name;
  for (const char* name : {"report.json", "report.-0049.json", "report.0000-.json",
                           "report.0000-0049.json.tmp", "report.0000-0049-step.json",
                           "report.0000-0049-stepx2.json", "report.00a0.json", "frame.0000.png"})
    EXPECT_FALSE(replay::isChunkReportFileName(name)) << name;
  EXPECT_TRUE(replay::isReportFileName("report.json"));
  EXPECT_TRUE(replay::isReportFileName("report.0000-0003.json"));
  EXPECT_FALSE(replay::isReportFileName("report.txt"));
}

TEST(Assemble, ChunksAssembleToTheSingleRunByteForByte) {
  if (!onlyCore()) GTEST_SKIP() << "the CLI runs without the validation layer";
  const fs::path root = testing::tempDir();
  const fs::path ref = root / "single", shot = root / "shot";
  CliRun r = replay(
      sample() + " --frames 0-11 --size 160x90 -q -o single --export single/edited.glb", root);
  ASSERT_EQ(r.code, 0) << r.err;

  renderChunk("0-3", shot);
  renderChunk("4-7", shot);
  EXPECT_TRUE(fs::exists(shot / "report.0000-0003.json"));
  EXPECT_TRUE(fs::exists(shot / "report.0004-0007.json"));
  EXPECT_FALSE(fs::exists(shot / "report.json"));
  // A chunk report records what the assemble step checks.
  const json chunk = readJson(shot / "report.0000-0003.json");
  EXPECT_EQ(chunk.at("settings").at("chunk"), true);
  ASSERT_EQ(chunk.at("frames").size(), 4u);
  EXPECT_EQ(chunk.at("frames")[0].at("sha256").get<std::string>().size(), 64u);

  // The third chunk has not arrived: refused, naming its frames; nothing written.
  r = replay("assemble shot --frames 0-11 --export shot/edited.glb", root);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_CONTAINS(r.err, "4 of 12 frames cannot be assembled");
  EXPECT_CONTAINS(r.err, "missing: frame.0008.png to frame.0011.png (4 frames)");
  EXPECT_FALSE(fs::exists(shot / "report.json"));
  EXPECT_FALSE(fs::exists(shot / "edited.glb"));

  renderChunk("8-11", shot);
  // A retried chunk writes the same bytes and records the same hashes.
  const auto before = framesIn(shot);
  const json reportBefore = readJson(shot / "report.0004-0007.json");
  renderChunk("4-7", shot);
  EXPECT_EQ(framesIn(shot), before);
  const json reportAfter = readJson(shot / "report.0004-0007.json");
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_EQ(reportAfter.at("frames")[i].at("sha256"), reportBefore.at("frames")[i].at("sha256"));

  r = replay("assemble shot --frames 0-11 --export shot/edited.glb", root);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_CONTAINS(r.out, "assembled 12 frame(s) of 3 chunk(s)");
  const auto single = framesIn(ref);
  ASSERT_EQ(single.size(), 12u);
  EXPECT_TRUE(framesIn(shot) == single) << "the assembled frames differ from the single run's";
  EXPECT_EQ(testing::readFile(shot / "edited.glb"), testing::readFile(ref / "edited.glb"));

  const json merged = readJson(shot / "report.json"), whole = readJson(ref / "report.json");
  EXPECT_EQ(withoutTimings(merged.at("strokes")), withoutTimings(whole.at("strokes")));
  for (const char* key : {"identity", "keyframes", "frame_count", "views", "inputs"})
    EXPECT_EQ(merged.at(key), whole.at(key)) << key;
  ASSERT_EQ(merged.at("frames").size(), 12u);
  for (std::size_t f = 0; f < 12; ++f) EXPECT_EQ(merged.at("frames")[f].at("frame"), f);
  EXPECT_EQ(merged.at("settings").at("frames"), "0-11");
  EXPECT_EQ(merged.at("settings").at("chunk"), false);
  EXPECT_EQ(merged.at("settings").at("export"), "shot/edited.glb");
  EXPECT_EQ(merged.at("totals").at("frames"), 12);
  ASSERT_EQ(merged.at("chunks").size(), 3u);
  double sum = 0;
  for (const json& c : merged.at("chunks")) {
    EXPECT_EQ(c.at("frames_used"), 4);
    EXPECT_EQ(c.at("device").at("name"), whole.at("device").at("name"));
    EXPECT_GT(c.at("totals").at("total_ms").get<double>(), 0.0);
    sum += c.at("totals").at("total_ms").get<double>();
  }
  EXPECT_DOUBLE_EQ(merged.at("totals").at("total_ms").get<double>(), sum);
  EXPECT_EQ(merged.at("chunks")[1].at("report"), "report.0004-0007.json");
  // files: the frames, the export and the report, each once.
  EXPECT_EQ(merged.at("files").size(), 14u);

  // In-process, under the validation layer: the export replay sends no message
  // and writes the same bytes.
  replay::AssembleOptions options;
  options.dir = shot;
  options.frames = replay::parseFrames("0-11");
  options.exportPath = root / "again.glb";
  options.validation = testing::validationFromEnvironment();
  const replay::AssembleResult result = replay::assemble(options);
  ASSERT_TRUE(result.exportRun.has_value());
  EXPECT_TRUE(result.exportRun->validationMessages.empty())
      << result.exportRun->validationMessages.front();
  EXPECT_EQ(testing::readFile(root / "again.glb"), testing::readFile(ref / "edited.glb"));
  EXPECT_EQ(result.frames, 12u);
}

TEST(Assemble, RefusesUnreportedForeignAndOtherShotsNamingThem) {
  if (!onlyCore()) GTEST_SKIP() << "the CLI runs without the validation layer";
  const fs::path root = testing::tempDir(), shot = root / "shot";
  renderChunk("0-3", shot);
  renderChunk("4-7", shot);
  const auto refused = [&](const std::string& args) {
    const CliRun r = replay("assemble shot " + args, root);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_FALSE(fs::exists(shot / "report.json")) << args;
    return r.err;
  };

  // Another run wrote frame 2 (here: frame 5's bytes).
  fs::copy_file(shot / "frame.0005.png", shot / "frame.0002.png",
                fs::copy_options::overwrite_existing);
  std::string err = refused("--frames 0-7");
  EXPECT_CONTAINS(err, "1 of 8 frames cannot be assembled");
  EXPECT_CONTAINS(err, "foreign: frame.0002.png (1 frame)");
  EXPECT_CONTAINS(err, "report.0000-0003.json recorded");
  renderChunk("0-3", shot);

  // A chunk whose report never arrived (failed, killed, still running).
  fs::remove(shot / "report.0004-0007.json");
  err = refused("--frames 0-7");
  EXPECT_CONTAINS(err, "in no chunk report: frame.0004.png to frame.0007.png (4 frames)");
  renderChunk("4-7", shot);

  // A frame range past what was rendered, and the shot's default (all).
  err = refused("--frames 0-9");
  EXPECT_CONTAINS(err, "missing: frame.0008.png to frame.0009.png");
  err = refused("");
  EXPECT_CONTAINS(err, "missing: frame.0008.png to frame.");

  // A chunk of another shot (another size) in the same folder.
  renderChunk("8-9", shot, "96x54");
  err = refused("--frames 0-7");
  EXPECT_CONTAINS(err, "chunk reports of 2 different shots");
  EXPECT_CONTAINS(err, "[report.0000-0003.json, report.0004-0007.json]; [report.0008-0009.json]");
  EXPECT_CONTAINS(err, "differ in height, width");
  fs::remove(shot / "report.0008-0009.json");

  // The export's log must be the one the chunks rendered.
  const fs::path other = root / "other.json";
  fs::copy_file(testing::sourceDir() / "strokes" / "cesiumman-animated.json", other);
  { std::ofstream(other, std::ios::app) << "\n"; }
  err = refused("--frames 0-7 --export shot/e.glb --strokes other.json");
  EXPECT_CONTAINS(err, "--strokes: other.json has SHA-256");
  EXPECT_CONTAINS(err, "the export must be of the same shot");
  EXPECT_FALSE(fs::exists(shot / "e.glb"));

  // No chunk report at all, and no folder.
  err = refused("--frames 0-7 --bake mtoon");
  EXPECT_CONTAINS(err, "--bake mtoon: needs --export");
  const CliRun none = replay("assemble nowhere", root);
  EXPECT_EQ(none.code, 2);
  EXPECT_CONTAINS(none.err, "assemble nowhere: no such folder");
  fs::create_directories(root / "empty");
  const CliRun empty = replay("assemble empty", root);
  EXPECT_EQ(empty.code, 2);
  EXPECT_CONTAINS(empty.err, "no chunk report (report.A-B.json)");

  // With every frame in place it assembles.
  const CliRun ok = replay("assemble shot --frames 0-7 -q", root);
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(shot / "report.json"));
}

TEST(Assemble, ChunkArgumentsAndMissingInputsFailBeforeAnyFrame) {
  if (!onlyCore()) GTEST_SKIP() << "the CLI runs without the validation layer";
  const fs::path root = testing::tempDir();
  const std::pair<std::string, std::string> cases[] = {
      {sample() + " --chunk -o out", "--chunk: expected --frames A-B (or A), the chunk's range"},
      {sample() + " --frames keys --chunk -o out", "got --frames keys"},
      {sample() + " --frames 0-3 --chunk --export out/e.glb -o out",
       "--chunk: a chunk writes no --export or --bake"},
      {sample() + " --frames 0-3 --chunk --overwrite -o out", "--chunk: not with --overwrite"},
      // The path mapping of a worker gone wrong: the scene is not where the job says.
      {"'" + (testing::sourceDir() / "strokes" / "cesiumman-animated.json").string() +
           "' /farm/assets/CesiumMan.gltf --frames 0-3 --chunk -o out",
       "/farm/assets/CesiumMan.gltf"},
  };
  for (const auto& [args, message] : cases) {
    const CliRun r = replay(args, root);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_CONTAINS(r.err, message);
    EXPECT_FALSE(fs::exists(root / "out")) << args;
  }
}

// Starts `locshade-replay <args>` with stdout and stderr to /dev/null.
pid_t start(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(LOCSHADE_REPLAY_BINARY));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

TEST(Assemble, AChunkKilledMidFrameLeavesNoPartialFileAndItsRetryAssembles) {
  if (!onlyCore()) GTEST_SKIP() << "the CLI runs without the validation layer";
  const fs::path root = testing::tempDir(), shot = root / "shot";
  CliRun r = replay(sample() + " --frames 0-47 --size 160x90 -q -o single", root);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto single = framesIn(root / "single");

  const std::vector<std::string> args = {
      (testing::sourceDir() / "strokes" / "cesiumman-animated.json").string(),
      testing::asset("CesiumMan/CesiumMan.gltf").string(),
      "--frames",
      "0-47",
      "--size",
      "160x90",
      "--chunk",
      "-q",
      "-o",
      shot.string()};
  const pid_t pid = start(args);
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  bool exited = false;
  while (std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    if (fs::exists(shot) && !framesIn(shot).empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (!exited) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(WIFSIGNALED(status)) << "the chunk finished before it could be killed";
  const auto left = framesIn(shot);
  EXPECT_LT(left.size(), single.size());
  for (const auto& [name, bytes] : left)
    EXPECT_TRUE(bytes == single.at(name)) << name << " is not the single run's (partial?)";
  EXPECT_FALSE(fs::exists(shot / "report.0000-0047.json"));

  r = replay("assemble shot --frames 0-47", root);
  EXPECT_EQ(r.code, 2);
  EXPECT_CONTAINS(r.err, "no chunk report (report.A-B.json) in the folder (its ");
  EXPECT_CONTAINS(r.err, "frame(s), frame.0000.png");
  EXPECT_CONTAINS(r.err, "are in no chunk report: their chunk failed, was killed");

  // The retry completes; assemble then clears what the killed run left.
  const pid_t retry = start(args);
  ASSERT_GT(retry, 0);
  ::waitpid(retry, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_TRUE(framesIn(shot) == single);
  r = replay("assemble shot --frames 0-47", root);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(temporariesIn(shot).empty());
  EXPECT_TRUE(framesIn(shot) == single);
}

TEST(Assemble, EveryHelpExampleRunsFromAClone) {
  if (!onlyCore()) GTEST_SKIP() << "the CLI runs without the validation layer";
  const fs::path dir = testing::tempDir() / "clone";
  fs::create_directories(dir);
  for (const char* name : {"strokes", "assets"})
    fs::create_directory_symlink(testing::sourceDir() / name, dir / name);
  const CliRun help = replay("assemble --help", dir);
  ASSERT_EQ(help.code, 0) << help.err;
  std::vector<std::string> examples;
  std::istringstream lines(help.out);
  for (std::string line; std::getline(lines, line);)
    if (line.starts_with("    locshade-replay ")) examples.push_back(line.substr(20));
  ASSERT_EQ(examples.size(), 3u) << help.out;
  for (const std::string& example : examples) {
    const CliRun r = replay(example, dir);
    EXPECT_EQ(r.code, 0) << "locshade-replay " << example << "\n" << r.err;
  }
  EXPECT_TRUE(fs::exists(dir / "farm-shot" / "report.json"));
  EXPECT_TRUE(fs::exists(dir / "farm-shot" / "edited.glb"));
}

}  // namespace
}  // namespace locshade
