// Nothing lost: locshade-replay (the real binary) killed with SIGKILL at
// several points of a run leaves no partial output. Every frame file present
// decodes fully and equals the same frame of a complete reference run byte
// for byte, a report present is complete JSON, and only ".tmp-*" temporaries
// may be left. A rerun into the same folder removes the temporaries of dead
// runs (not those of live processes, not files it does not recognise as its
// outputs), completes, and gives exactly the reference frames.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "testing/assets.h"
#include "testing/gpu.h"

namespace locshade {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool isTemporary(const std::string& name) {
  return name.starts_with(".tmp-");
}

bool isFrame(const std::string& name) {
  return name.starts_with("frame.") && name.ends_with(".png");
}

// locshade-replay on the sample, into `out`, stdout and stderr to `log`.
pid_t startReplay(const fs::path& out, const fs::path& log) {
  const std::vector<std::string> args = {
      LOCSHADE_REPLAY_BINARY,
      (testing::sourceDir() / "strokes" / "cesiumman-animated.json").string(),
      testing::asset("CesiumMan/CesiumMan.gltf").string(),
      "--size",
      "320x180",
      "-q",
      "-o",
      out.string()};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec.
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(fd);
  return pid;
}

// Waits for `pid`; its wait status.
int reap(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

std::string describeStatus(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "signal " + std::to_string(WTERMSIG(status));
  return "status " + std::to_string(status);
}

// Polls every millisecond until `when` holds or the child exits; then
// SIGKILLs it (if still running) and reaps it. Returns the wait status.
int killWhen(pid_t pid, const std::function<bool(double ms)>& when) {
  const auto start = Clock::now();
  for (;;) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return status;  // finished first
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    if (when(ms) || ms > 120000.0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(pid, SIGKILL);
  return reap(pid);
}

std::size_t countNames(const fs::path& dir, bool (*match)(const std::string&)) {
  std::size_t n = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (match(it->path().filename().string())) ++n;
  return n;
}

// An 8-bit RGBA PNG that OpenImageIO decodes in full.
::testing::AssertionResult decodesFully(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) return ::testing::AssertionFailure() << path << ": " << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<std::uint8_t> pixels(spec.image_bytes());
  if (spec.width != 320 || spec.height != 180 || spec.nchannels != 4)
    return ::testing::AssertionFailure() << path << ": " << spec.width << "x" << spec.height;
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, pixels.data()))
    return ::testing::AssertionFailure() << path << ": " << in->geterror();
  return ::testing::AssertionSuccess();
}

// Everything in `dir` is a complete output or a temporary. Returns how many
// frames and temporaries there are.
std::pair<std::size_t, std::size_t> checkNothingPartial(
    const fs::path& dir, const std::map<std::string, std::string>& reference,
    const std::string& when) {
  std::size_t frames = 0, temporaries = 0;
  if (!fs::exists(dir)) return {0, 0};
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (isTemporary(name)) {
      ++temporaries;
    } else if (isFrame(name)) {
      ++frames;
      const auto ref = reference.find(name);
      if (ref == reference.end()) {
        ADD_FAILURE() << when << ": " << name << " is no frame of the reference run";
        continue;
      }
      EXPECT_TRUE(decodesFully(e.path())) << when;
      EXPECT_TRUE(testing::readFile(e.path()) == ref->second)
          << when << ": " << name << " differs from the reference run's";
    } else if (name == "report.json") {
      const auto report = nlohmann::json::parse(testing::readFile(e.path()), nullptr, false);
      EXPECT_FALSE(report.is_discarded()) << when << ": report.json is not complete JSON";
      EXPECT_TRUE(report.contains("frames")) << when;
    } else {
      ADD_FAILURE() << when << ": unexpected file " << name;
    }
  }
  return {frames, temporaries};
}

TEST(ReplayKillTest, KilledRunsLeaveNoPartialFileAndRerunCompletes) {
  if (testing::validationFromEnvironment() == gpu::Validation::Synchronization ||
      testing::validationFromEnvironment() == gpu::Validation::GpuAssisted)
    GTEST_SKIP() << "the CLI runs without the validation layer: the core run covers this";
  const fs::path root = testing::tempDir();

  // A complete reference run (it also warms Mesa's shader cache).
  const fs::path refDir = root / "reference";
  const auto refStart = Clock::now();
  const int refStatus = reap(startReplay(refDir, root / "reference.log"));
  const double refMs = std::chrono::duration<double, std::milli>(Clock::now() - refStart).count();
  ASSERT_TRUE(WIFEXITED(refStatus) && WEXITSTATUS(refStatus) == 0)
      << describeStatus(refStatus) << "\n"
      << testing::readFile(root / "reference.log");
  std::map<std::string, std::string> reference;
  for (const fs::directory_entry& e : fs::directory_iterator(refDir)) {
    const std::string name = e.path().filename().string();
    EXPECT_FALSE(isTemporary(name)) << name;
    if (isFrame(name)) reference[name] = testing::readFile(e.path());
  }
  ASSERT_GE(reference.size(), 40u);

  // Kill points: fixed times, fractions of the reference run, and events
  // (the first temporary, the first frame, half the frames) so that some
  // kills land while frames are being written whatever the machine's speed.
  const fs::path out = root / "out";
  struct Kill {
    std::string name;
    std::function<bool(double)> when;
    bool mustBeKilled;
  };
  std::vector<Kill> kills;
  for (double ms : {50.0, 150.0, 300.0, 600.0})
    kills.push_back(
        {"after " + std::to_string(int(ms)) + " ms", [ms](double t) { return t >= ms; }, false});
  for (double f : {0.3, 0.6, 0.9})
    kills.push_back({"at " + std::to_string(int(f * 100)) + "% of the reference run",
                     [f, refMs](double t) { return t >= f * refMs; }, false});
  kills.push_back(
      {"when a temporary appears", [&](double) { return countNames(out, isTemporary) > 0; }, true});
  kills.push_back(
      {"when a frame appears", [&](double) { return countNames(out, isFrame) > 0; }, true});
  const std::size_t half = reference.size() / 2;
  kills.push_back({"when half the frames exist",
                   [&, half](double) { return countNames(out, isFrame) >= half; }, true});

  std::size_t killedMidFrames = 0, temporariesLeft = 0;
  for (const Kill& k : kills) {
    // The event kills start from an empty folder, so their event is this run's.
    if (k.mustBeKilled) fs::remove_all(out);
    const pid_t pid = startReplay(out, root / "killed.log");
    ASSERT_GT(pid, 0);
    const int status = killWhen(pid, k.when);
    const bool killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
    if (k.mustBeKilled)
      EXPECT_TRUE(killed) << k.name << ": " << describeStatus(status);
    else
      EXPECT_TRUE(killed || (WIFEXITED(status) && WEXITSTATUS(status) == 0))
          << k.name << ": " << describeStatus(status) << "\n"
          << testing::readFile(root / "killed.log");
    const auto [frames, temporaries] = checkNothingPartial(out, reference, "killed " + k.name);
    if (killed && frames > 0 && frames < reference.size()) ++killedMidFrames;
    std::cout << "[ killed  ] " << k.name << ": " << describeStatus(status) << ", " << frames
              << " frames, " << temporaries << " temporaries\n";
    temporariesLeft += temporaries;
  }
  EXPECT_GE(killedMidFrames, 1u) << "no kill landed while frames were being written";
  std::cout << "[ killed  ] " << kills.size() << " runs (reference " << refMs << " ms), "
            << killedMidFrames << " mid-frames, " << temporariesLeft
            << " temporaries left in all\n";

  // Temporaries of the rerun's kind: a dead run's (to remove), a live
  // process's (this test's: kept), and one of a file that is no output (kept).
  fs::create_directories(out);
  const pid_t dead = startReplay(root / "unused", root / "dead.log");
  ASSERT_GT(dead, 0);
  ::kill(dead, SIGKILL);
  reap(dead);
  const std::string deadTemp = ".tmp-" + std::to_string(dead) + "-0-frame.0003.png";
  const std::string liveTemp = ".tmp-" + std::to_string(::getpid()) + "-0-frame.0004.png";
  const std::string foreignTemp = ".tmp-" + std::to_string(dead) + "-0-notes.txt";
  for (const std::string& name : {deadTemp, liveTemp, foreignTemp})
    std::ofstream(out / name) << "partial";

  // The rerun completes, leaves only the temporaries it must keep, and gives
  // the reference frames byte for byte.
  const int status = reap(startReplay(out, root / "rerun.log"));
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << describeStatus(status) << "\n"
      << testing::readFile(root / "rerun.log");
  std::vector<std::string> temporaries;
  for (const fs::directory_entry& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (isTemporary(name)) temporaries.push_back(name);
  }
  std::sort(temporaries.begin(), temporaries.end());
  std::vector<std::string> kept = {foreignTemp, liveTemp};
  std::sort(kept.begin(), kept.end());
  EXPECT_EQ(temporaries, kept);
  for (const std::string& name : kept) fs::remove(out / name);
  const auto [frames, left] = checkNothingPartial(out, reference, "after the rerun");
  EXPECT_EQ(frames, reference.size());
  EXPECT_EQ(left, 0u);
  EXPECT_TRUE(fs::exists(out / "report.json"));
}

}  // namespace
}  // namespace locshade
