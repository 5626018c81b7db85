// The painter as strict as the log: a
// message's duplicate keys are refused by the log's reader, a request's
// "render" is checked against the timeline its change makes, the timeline
// follows the replay's rule, an export never overwrites the scene or the
// log, saves say why they fail, killed saves' temporaries are cleaned, error
// replies are terminal-safe; and the guard's connection slots and repeated
// headers (cli/paint/guard.h), without sockets.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

#include "edit/stroke_log.h"
#include "error.h"
#include "paint/guard.h"
#include "paint/protocol.h"
#include "scene/load.h"
#include "session/shot.h"
#include "testing/assets.h"
#include "testing/gpu.h"

namespace locshade::paint {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The bundled cow: a static scene (a 48-frame timeline by default).
class PaintHostileTest : public testing::GpuTest {
 protected:
  static void SetUpTestSuite() {
    scene_ = new scene::Scene(scene::load(testing::asset("static/spot.glb")));
  }
  static void TearDownTestSuite() {
    delete scene_;
    scene_ = nullptr;
  }

  PainterSettings settings(const fs::path& dir) const {
    PainterSettings s;
    s.scenePath = testing::asset("static/spot.glb");
    s.logPath = dir / "painted.json";
    s.exportPath = dir / "painted.glb";
    s.session.render.width = 96;
    s.session.render.height = 54;
    return s;
  }
  std::unique_ptr<Painter> open(const PainterSettings& s,
                                const edit::StrokeLog& log = edit::StrokeLog{}) {
    return std::make_unique<Painter>(context(), *scene_, log, s);
  }

  struct Reply {
    std::vector<json> texts;
    std::size_t frames = 0;
  };
  static Reply send(Painter& painter, const std::string& message) {
    Reply r;
    for (const Outgoing& o : painter.handle(message)) {
      if (o.binary)
        ++r.frames;
      else
        r.texts.push_back(json::parse(o.data));
    }
    return r;
  }
  static std::string error(Painter& painter, const std::string& message) {
    const Reply r = send(painter, message);
    EXPECT_EQ(r.texts.size(), 1u) << message;
    EXPECT_EQ(r.frames, 0u) << message;
    if (r.texts.empty() || r.texts[0]["type"] != "error") return "<no error>";
    return r.texts[0]["message"].get<std::string>();
  }

  static scene::Scene* scene_;
};

scene::Scene* PaintHostileTest::scene_ = nullptr;

// An intensity stroke on vertex 0 of the cow at `frame` (JSON text).
std::string strokeAt(int frame) {
  return R"({"frame":)" + std::to_string(frame) +
         R"(,"brush":"intensity","magnitude":0.2,"radius":0.1,"samples":[{"vertex":0}]})";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

// A stroke with a key given twice ("radius": 0.16, "radius": 0.5) was
// applied, last one winning, though a log holding it is refused: messages
// are read by the log's reader now.
TEST_F(PaintHostileTest, DuplicateKeysAreRefusedAsALogRefusesThem) {
  auto painter = open(settings(testing::tempDir()));
  EXPECT_EQ(
      error(*painter, R"({"type":"apply","stroke":{"frame":0,"brush":"intensity",)"
                      R"("magnitude":0.2,"radius":0.16,"radius":0.5,"samples":[{"vertex":0}]}})"),
      "message: stroke.radius: duplicate key");
  EXPECT_EQ(error(*painter, R"({"type":"hello","type":"render","frame":0})"),
            "message: type: duplicate key");
  EXPECT_EQ(error(*painter, R"({"type":"render","frame":0,"camera":{"eye":[0,0,3],)"
                            R"("eye":[0,0,4],"target":[0,0,0],"up":[0,1,0],"yfov":0.5}})"),
            "message: camera.eye: duplicate key");
  EXPECT_EQ(painter->session().strokeCount(), 0u);
  // The same stroke without the repeat applies.
  EXPECT_EQ(send(*painter, R"({"type":"apply","stroke":)" + strokeAt(0) + "}").texts.at(0)["type"],
            "applied");
}

// "render" on the frame the stroke itself adds (a new last keyframe) was
// refused before the stroke was applied ("must be in 0 .. 47, got 48").
TEST_F(PaintHostileTest, RenderIsCheckedAgainstTheTimelineItsChangeMakes) {
  auto painter = open(settings(testing::tempDir()));
  ASSERT_EQ(painter->session().timelineFrames(), 48);
  const Reply r =
      send(*painter, R"({"type":"apply","stroke":)" + strokeAt(48) + R"(,"render":{"frame":48}})");
  ASSERT_EQ(r.texts.size(), 3u) << r.texts.at(0).dump();
  EXPECT_EQ(r.texts[0]["type"], "applied");
  EXPECT_EQ(r.texts[1]["frame_count"], 49);
  EXPECT_EQ(r.texts[2]["type"], "frame");
  EXPECT_EQ(r.texts[2]["frame"], 48);
  EXPECT_EQ(r.frames, 1u);
  // Past the timeline the stroke makes, the whole request is refused.
  EXPECT_EQ(
      error(*painter, R"({"type":"apply","stroke":)" + strokeAt(60) + R"(,"render":{"frame":61}})"),
      "apply.render.frame: must be in 0 .. 60, got 61");
  EXPECT_EQ(painter->session().strokeCount(), 1u);
  // Requests that carry no stroke cannot lengthen it: checked first.
  EXPECT_EQ(error(*painter, R"({"type":"undo","render":{"frame":49}})"),
            "undo.render.frame: must be in 0 .. 48, got 49");
  EXPECT_EQ(painter->session().strokeCount(), 1u);
}

// The painter's timeline for a static scene ignored the log's light keys (48
// frames where the replay gives 49): it is the session's rule now, covering
// every frame the replay moves.
TEST_F(PaintHostileTest, TimelineCoversTheFramesTheReplayMoves) {
  const edit::StrokeLog log = edit::parseStrokeLog(
      R"({"locshade": 1, "strokes": [], "lights": [{"type": "directional",
          "keys": [{"frame": 0, "direction": [0, 0, -1]}, {"frame": 48, "direction": [1, 0, -1]}]}]})",
      "keys.json");
  auto painter = open(settings(testing::tempDir()), log);
  const session::Shot shot = session::resolveShot(log, *scene_, 16.0 / 9.0);
  EXPECT_EQ(shot.frameCount, 49);
  EXPECT_EQ(painter->session().timelineFrames(), 49);
  EXPECT_EQ(send(*painter, R"({"type":"hello"})").texts.at(0)["frame_count"], 49);
  EXPECT_EQ(send(*painter, R"({"type":"render","frame":48})").frames, 1u);
}

// An export named like the scene overwrote it; like the log, it replaced it.
TEST_F(PaintHostileTest, ExportNeverOverwritesTheSceneOrTheLog) {
  const fs::path dir = testing::tempDir();
  const fs::path scene = dir / "spot.glb";
  fs::copy_file(testing::asset("static/spot.glb"), scene, fs::copy_options::overwrite_existing);
  PainterSettings s = settings(dir);
  s.scenePath = scene;
  s.exportPath = scene;
  auto painter = open(s);
  EXPECT_CONTAINS(error(*painter, R"({"type":"export"})"),
                  "export \"" + scene.string() + "\": is the scene");
  s.exportPath = s.logPath;
  std::ofstream(*s.logPath) << R"({"locshade": 1, "strokes": []})";
  auto logged = open(s);
  EXPECT_CONTAINS(error(*logged, R"({"type":"export"})"), "is the stroke log (--log)");
  // A stranger's file needs --overwrite; an earlier export does not.
  s.exportPath = dir / "theirs.glb";
  std::ofstream(*s.exportPath) << "not mine";
  EXPECT_CONTAINS(error(*open(s), R"({"type":"export"})"),
                  "the file exists and is not a locshade export");
  s.overwrite = true;
  EXPECT_EQ(send(*open(s), R"({"type":"export"})").texts.at(0)["type"], "exported");
  s.overwrite = false;
  EXPECT_EQ(send(*open(s), R"({"type":"export"})").texts.at(0)["type"], "exported");
}

// A save into a folder it cannot write named the temporary file but not
// why; killed saves' temporaries were never cleaned.
TEST_F(PaintHostileTest, SavesSayWhyAndKilledSavesAreCleaned) {
  const fs::path dir = testing::tempDir() / "saves";
  fs::create_directories(dir);
  PainterSettings s = settings(dir);
  auto painter = open(s);
  fs::remove_all(dir);
  const std::string why = error(*painter, R"({"type":"save"})");
  EXPECT_CONTAINS(why, "cannot write " + (dir / "painted.json").string() +
                           ": cannot create its temporary file .tmp-");
  EXPECT_CONTAINS(why, "painted.json there: No such file or directory");
  // Temporaries of the log's and the export's names left by a dead process
  // (pid past any Linux pid) go at start; others stay.
  fs::create_directories(dir);
  for (const char* name : {".tmp-1073741824-0-painted.json", ".tmp-1073741824-3-painted.glb",
                           ".tmp-1073741824-1-other.json", "painted.json.bak"})
    std::ofstream(dir / name) << "x";
  open(s);
  EXPECT_FALSE(fs::exists(dir / ".tmp-1073741824-0-painted.json"));
  EXPECT_FALSE(fs::exists(dir / ".tmp-1073741824-3-painted.glb"));
  EXPECT_TRUE(fs::exists(dir / ".tmp-1073741824-1-other.json"));
  EXPECT_TRUE(fs::exists(dir / "painted.json.bak"));
}

// Error replies echo input escaped and cut, as every message does (text.h).
TEST_F(PaintHostileTest, ErrorRepliesAreTerminalSafe) {
  auto painter = open(settings(testing::tempDir()));
  const std::string hostile = "\\u001b]0;owned\\u0007\\u001b[2J" + std::string(100'000, 'x');
  const std::string message =
      error(*painter, R"({"type":"render","frame":0,"view":")" + hostile + R"("})");
  EXPECT_CONTAINS(message,
                  R"(render.view: must be "toon", "offset", "contours" or "before-after", )"
                  R"(got "\x1b]0;owned\x07\x1b[2Jxx)");
  EXPECT_CONTAINS(message, R"(..." (100014 characters))");
  EXPECT_EQ(message.find('\x1b'), std::string::npos);
  EXPECT_LT(message.size(), 300u);
  EXPECT_CONTAINS(error(*painter, R"({"type":"pick","frame":0,"uv":[0.5,0.5],"radius":1e300})"),
                  "pick.radius: must be in (0, 1e+18], got 1e+300");
  EXPECT_CONTAINS(error(*painter, R"({"type":"render","frame":0,"camera":{"eye":[0,0,3],)"
                                  R"("target":[0,0,0],"up":[0,1,0],"yfov":1e-300}})"),
                  "render.camera.yfov: must be in [1.7453292519943296e-05, pi) radians");
  EXPECT_CONTAINS(error(*painter, R"({"type":"render","frame":18446744073709551615})"),
                  "render.frame: must be in 0 .. 10000000, got 18446744073709551615");
}

// ---- the guard, without sockets ----

Request request(const std::string& target) {
  Request r;
  r.method = "GET";
  r.target = target;
  r.host = "127.0.0.1:8123";
  return r;
}

// A second Host header passed the Host check (only the first was read).
TEST(PaintHostileGuardTest, RepeatedHostOriginOrKeyHeadersAreRefused) {
  const std::string token(32, 'a');
  const Guard guard(token, {"127.0.0.1"}, 8123);
  const std::string base = "/" + token + "/";
  EXPECT_EQ(guard.check(request(base)).status, 200);
  Request host = request(base);
  host.hostHeaders = 2;
  const Verdict v = guard.check(host);
  EXPECT_EQ(v.status, 400);
  EXPECT_EQ(v.reason, "the Host header is repeated (2 times); send it once");
  Request origin = request(base);
  origin.originHeaders = 2;
  EXPECT_EQ(guard.check(origin).reason, "the Origin header is repeated (2 times); send it once");
  const std::string wsPath = base + "ws";
  Request key = request(wsPath);
  key.upgrade = true;
  key.webSocketKeyHeaders = 1;
  EXPECT_TRUE(guard.check(key).webSocket);
  key.webSocketKeyHeaders = 3;
  EXPECT_EQ(guard.check(key).status, 400);
}

// 32 idle TCP connections locked a real client out for about 11 s: a new
// client takes the longest-idle slot; only busy slots give a 503; idle ones
// expire sooner than busy ones; WebSockets never.
TEST(PaintHostileGuardTest, IdleConnectionsNeverLockAClientOut) {
  using Clock = ConnectionSlots::Clock;
  using State = ConnectionSlots::State;
  const Clock::time_point t0{};
  ConnectionSlots slots(4);
  for (int id = 0; id < 4; ++id)
    EXPECT_TRUE(slots.admit(id, t0 + std::chrono::milliseconds(id)).admitted);
  const auto next = slots.admit(4, t0 + std::chrono::seconds(1));
  EXPECT_TRUE(next.admitted);
  EXPECT_EQ(next.closeFirst, 0);  // the longest idle
  slots.set(1, State::Busy, t0);
  slots.set(2, State::WebSocket, t0);
  slots.set(3, State::Busy, t0);
  slots.set(4, State::Busy, t0);
  const auto full = slots.admit(5, t0 + std::chrono::seconds(1));
  EXPECT_FALSE(full.admitted);  // every slot busy: 503 and Retry-After
  EXPECT_FALSE(full.closeFirst.has_value());
  slots.set(3, State::Idle, t0 + std::chrono::seconds(1));
  EXPECT_TRUE(slots.expired(t0 + std::chrono::milliseconds(3999)).empty());
  EXPECT_EQ(slots.expired(t0 + std::chrono::seconds(4)), std::vector<int>{3});
  EXPECT_EQ(slots.expired(t0 + std::chrono::seconds(10)), (std::vector<int>{1, 4}));
  EXPECT_TRUE(slots.expired(t0 + std::chrono::hours(10)).empty());
  EXPECT_EQ(slots.size(), 1u);  // the WebSocket
  slots.release(2);
  EXPECT_EQ(slots.size(), 0u);
}

}  // namespace
}  // namespace locshade::paint
