// The painter's protocol (cli/paint/protocol.h) on LeePerrySmith, without
// sockets: a painted stroke is recorded as triangle samples and the saved log
// replays to the painter's frame byte for byte; undo and redo give the frames
// before and after; every bad message gets one error and changes nothing;
// save, export, set-camera and pick do what docs/painter-protocol.md says.
// The request guard (cli/paint/guard.h) is tested at the end.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <iterator>
#include <optional>
#include <set>

#include "edit/stroke_log.h"
#include "error.h"
#include "paint/frame_encoding.h"
#include "paint/guard.h"
#include "paint/protocol.h"
#include "replay/info.h"
#include "scene/load.h"
#include "testing/assets.h"
#include "testing/gpu.h"

namespace locshade::paint {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The sample log's camera and light (strokes/lee-shade-below-eye.json); its
// stroke's screen points are the drag below.
edit::StrokeLog leeHeader() {
  edit::StrokeLog log = edit::parseStrokeLog(
      testing::readFile(testing::sourceDir() / "strokes" / "lee-shade-below-eye.json"), "lee");
  log.strokes.clear();
  return log;
}

constexpr const char* kDrag =
    R"("points":[[0.36,0.36],[0.38,0.365],[0.40,0.37],[0.42,0.365],[0.44,0.36]])";
constexpr const char* kDark = R"("stroke":{"brush":"dark","radius":0.012,"band":0.012})";

struct Reply {
  std::vector<json> texts;
  std::vector<std::string> frames;  // binary messages
};

class PaintProtocolTest : public testing::GpuTest {
 protected:
  static void SetUpTestSuite() {
    scene_ = new scene::Scene(scene::load(testing::asset("LeePerrySmith/LeePerrySmith.glb")));
  }
  static void TearDownTestSuite() {
    delete scene_;
    scene_ = nullptr;
  }

  std::unique_ptr<Painter> open(const edit::StrokeLog& log = leeHeader()) {
    PainterSettings settings;
    settings.scenePath = "LeePerrySmith.glb";
    settings.logPath = testing::tempDir() / "painted.json";
    settings.exportPath = testing::tempDir() / "painted.glb";
    settings.session.render.width = 192;  // 16:9, as the sample's screen points assume
    settings.session.render.height = 108;
    return std::make_unique<Painter>(context(), *scene_, log, settings);
  }

  static Reply send(Painter& painter, const std::string& message) {
    Reply r;
    for (const Outgoing& o : painter.handle(message)) {
      if (o.binary)
        r.frames.push_back(o.data);
      else
        r.texts.push_back(json::parse(o.data));
    }
    return r;
  }
  static std::string frameOf(Painter& painter, int frame = 0) {
    const Reply r = send(painter, R"({"type":"render","frame":)" + std::to_string(frame) + "}");
    EXPECT_EQ(r.frames.size(), 1u);
    return r.frames.empty() ? "" : r.frames[0];
  }
  static json stateOf(Painter& painter) {
    const Reply r = send(painter, R"({"type":"hello"})");
    json state = r.texts.at(0);
    EXPECT_EQ(state["type"], "state");
    for (json& record : state["strokes"]) record.erase("ms");  // times vary
    return state;
  }

  static scene::Scene* scene_;
};

scene::Scene* PaintProtocolTest::scene_ = nullptr;

std::size_t differingPixels(const std::string& a, const std::string& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 3 < a.size() && i + 3 < b.size(); i += 4)
    if (a.compare(i, 4, b, i, 4) != 0) ++n;
  return n;
}

TEST_F(PaintProtocolTest, PaintedStrokeIsSavedAsTriangleSamplesAndReplaysToTheSameFrame) {
  auto painter = open();
  const std::string before = frameOf(*painter);
  ASSERT_EQ(before.size(), 192u * 108u * 4u);
  const Reply r = send(*painter, std::string(R"({"type":"paint","id":7,"frame":0,)") + kDrag + "," +
                                     kDark + R"(,"render":{"frame":0}})");
  ASSERT_EQ(r.texts.size(), 3u) << r.texts[0].dump();  // applied, state, frame
  EXPECT_EQ(r.texts[0]["type"], "applied");
  EXPECT_EQ(r.texts[0]["id"], 7);
  const json& stroke = r.texts[0]["stroke"];
  EXPECT_EQ(stroke["target"], "LeePerrySmith");
  ASSERT_EQ(stroke["samples"].size(), 5u);
  EXPECT_TRUE(stroke["samples"][0].contains("triangle"));
  EXPECT_TRUE(stroke["samples"][0].contains("barycentric"));
  EXPECT_GT(r.texts[0]["record"]["d_vertices"].get<int>(), 0);
  EXPECT_EQ(r.texts[1]["type"], "state");
  EXPECT_EQ(r.texts[1]["keyframes"], json::array({0}));
  EXPECT_EQ(r.texts[2]["type"], "frame");
  EXPECT_EQ(r.texts[2]["id"], 7);
  ASSERT_EQ(r.frames.size(), 1u);
  const std::string after = r.frames[0];
  // A dark stroke below the eye: some pixels darker, most untouched.
  const std::size_t changed = differingPixels(before, after);
  EXPECT_GT(changed, 10u);
  EXPECT_LT(changed, 192u * 108u / 10u);

  // The saved log, opened by a fresh painter (as locshade-replay opens it),
  // renders the same bytes.
  const Reply saved = send(*painter, R"({"type":"save"})");
  ASSERT_EQ(saved.texts.at(0)["type"], "saved") << saved.texts[0].dump();
  const fs::path logPath = saved.texts[0]["path"].get<std::string>();
  const edit::StrokeLog log = edit::loadStrokeLog(logPath);
  ASSERT_EQ(log.strokes.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<edit::TriangleSample>(log.strokes[0].samples[0]));
  EXPECT_TRUE(stateOf(*painter)["saved"].get<bool>());
  auto replayed = open(log);
  EXPECT_EQ(frameOf(*replayed), after);

  // A second keyframe, painted on another frame from another view.
  const Reply second =
      send(*painter, std::string(R"({"type":"paint","frame":6,"camera":{"eye":[1,0.9,10.4],)") +
                         R"("target":[0,0.6,0],"up":[0,1,0],"yfov":0.5236},)" + kDrag + "," +
                         kDark + "}");
  ASSERT_EQ(second.texts.at(0)["type"], "applied") << second.texts[0].dump();
  EXPECT_EQ(second.texts[1]["keyframes"], json::array({0, 6}));
  EXPECT_FALSE(second.texts[1]["saved"].get<bool>());
}

TEST_F(PaintProtocolTest, UndoAndRedoGiveTheFramesBeforeAndAfter) {
  auto painter = open();
  const std::string before = frameOf(*painter);
  const Reply painted = send(*painter, std::string(R"({"type":"paint","frame":0,)") + kDrag + "," +
                                           kDark + R"(,"render":{"frame":0}})");
  ASSERT_EQ(painted.frames.size(), 1u) << painted.texts[0].dump();
  const Reply undone = send(*painter, R"({"type":"undo","render":{"frame":0}})");
  ASSERT_EQ(undone.frames.size(), 1u);
  EXPECT_EQ(undone.texts[0]["type"], "state");
  EXPECT_FALSE(undone.texts[0]["can_undo"].get<bool>());
  EXPECT_TRUE(undone.texts[0]["can_redo"].get<bool>());
  EXPECT_EQ(undone.frames[0], before);
  const Reply redone = send(*painter, R"({"type":"redo","render":{"frame":0}})");
  ASSERT_EQ(redone.frames.size(), 1u);
  EXPECT_EQ(redone.frames[0], painted.frames[0]);
}

// Each bad message: one error reply naming what is wrong, the session and
// its frame unchanged.
TEST_F(PaintProtocolTest, BadMessagesGetOneErrorAndChangeNothing) {
  auto painter = open();
  ASSERT_EQ(send(*painter, std::string(R"({"type":"paint","frame":0,)") + kDrag + "," + kDark + "}")
                .texts.at(0)["type"],
            "applied");
  const json state = stateOf(*painter);
  const std::string frame = frameOf(*painter);
  const std::string log = painter->session().logJson();
  const std::pair<std::string, std::string> cases[] = {
      {"{\"type\":", "invalid JSON"},
      {"[1,2]", "must be a JSON object"},
      {R"({"id":1})", "type: is required"},
      {R"({"type":"paint-all"})", "unknown message type"},
      {R"({"type":"hello","colour":1})", "hello.colour: unknown field"},
      {R"({"type":"render","frame":0,"view":"x-ray"})", "render.view: must be"},
      {R"({"type":"render","frame":9999})", "render.frame: must be in 0 .."},
      {R"({"type":"render","frame":0,"camera":{"eye":[0,0,1],"target":[0,0,1],"up":[0,1,0],)"
       R"("yfov":0.5}})",
       "render.camera.target: must differ from eye"},
      {R"({"type":"paint","frame":0,"points":[[0.4,NaN]],"stroke":{"brush":"dark","radius":1}})",
       "invalid JSON"},
      {R"({"type":"paint","frame":0,"points":[[0.4,"NaN"]],"stroke":{"brush":"dark","radius":1}})",
       "paint.points[0][1]: must be a number"},
      {std::string(R"({"type":"paint","frame":0,)") + kDrag +
           R"(,"stroke":{"brush":"dark","radius":-1}})",
       "strokes[1].radius"},
      {std::string(R"({"type":"paint","frame":0,)") + kDrag +
           R"(,"stroke":{"brush":"dark","radius":0.01,"samples":[]}})",
       "paint.stroke.samples: is set by the server"},
      {R"({"type":"paint","frame":0,"points":[[0.01,0.01],[0.02,0.01]],)"
       R"("stroke":{"brush":"dark","radius":0.01}})",
       "none of the 2 points lands on a surface"},
      {std::string(R"({"type":"paint","frame":0,)") + kDrag +
           R"(,"stroke":{"brush":"dark","light":3,"radius":0.01}})",
       "strokes[1].light"},
      {std::string(R"({"type":"paint","frame":0,)") + kDrag + "," + kDark +
           R"(,"render":{"frame":0,"view":"x"}})",
       "paint.render.view: must be"},
      {R"({"type":"apply","stroke":{"frame":0,"brush":"dark","radius":0.01,)"
       R"("samples":[{"vertex":99999999}]}})",
       "strokes[1].samples[0]"},
      {R"({"type":"set-camera","camera":null})", "set-camera.camera: must be a camera"},
      {R"({"type":"pick","frame":0,"uv":[0.5,0.5],"radius":0})", "pick.radius: must be in (0, "},
      {std::string(R"({"type":"hello","x":)") + std::string(100, '[') + std::string(100, ']') + "}",
       "nested deeper than 32"},
      {R"({"type":"hello","id":-4})", "id: must be an integer"},
  };
  for (const auto& [message, expected] : cases) {
    const Reply r = send(*painter, message);
    ASSERT_EQ(r.texts.size(), 1u) << message;
    EXPECT_TRUE(r.frames.empty()) << message;
    EXPECT_EQ(r.texts[0]["type"], "error") << message;
    const std::string text = r.texts[0]["message"].get<std::string>();
    EXPECT_NE(text.find(expected), std::string::npos) << message << "\n  -> " << text;
    EXPECT_EQ(painter->session().logJson(), log) << message;
  }
  EXPECT_EQ(stateOf(*painter), state);
  EXPECT_EQ(frameOf(*painter), frame);
  // Undo with nothing to undo, after undoing the one stroke.
  send(*painter, R"({"type":"undo"})");
  const Reply nothing = send(*painter, R"({"type":"undo","id":3})");
  ASSERT_EQ(nothing.texts.size(), 1u);
  EXPECT_EQ(nothing.texts[0]["message"], "undo: there is nothing to undo");
  EXPECT_EQ(nothing.texts[0]["id"], 3);
}

TEST_F(PaintProtocolTest, SaveExportAndSetCamera) {
  auto painter = open();
  send(*painter, std::string(R"({"type":"paint","frame":0,)") + kDrag + "," + kDark + "}");
  const Reply exported = send(*painter, R"({"type":"export"})");
  ASSERT_EQ(exported.texts.at(0)["type"], "exported") << exported.texts[0].dump();
  EXPECT_GT(exported.texts[0]["bytes"].get<std::size_t>(), 1000u);
  EXPECT_EQ(testing::readFile(exported.texts[0]["path"].get<std::string>()).substr(0, 4), "glTF");

  // The page's view becomes the log's camera; the stroke is applied again.
  const Reply moved =
      send(*painter, R"({"type":"set-camera","camera":{"eye":[2,1,10],"target":[0,0.6,0],)"
                     R"("up":[0,1,0],"yfov":0.6},"render":{"frame":0}})");
  ASSERT_EQ(moved.texts.at(0)["type"], "state") << moved.texts[0].dump();
  EXPECT_EQ(moved.texts[0]["strokes"].size(), 1u);
  EXPECT_EQ(moved.texts[1]["camera"]["eye"], json::array({2.0, 1.0, 10.0}));
  const edit::StrokeLog log = painter->session().log();
  ASSERT_TRUE(log.camera.has_value());
  EXPECT_DOUBLE_EQ(log.camera->eye.x, 2.0);
  EXPECT_NEAR(log.camera->yfovDeg, 0.6 * 180.0 / 3.14159265358979, 1e-9);
  EXPECT_EQ(log.strokes.size(), 1u);

  // Without --log and --export there is nowhere to write.
  PainterSettings bare;
  bare.scenePath = "LeePerrySmith.glb";
  bare.session.render.width = 64;
  bare.session.render.height = 36;
  Painter nowhere(context(), *scene_, leeHeader(), bare);
  EXPECT_NE(send(nowhere, R"({"type":"save"})")
                .texts.at(0)["message"]
                .get<std::string>()
                .find("without --log"),
            std::string::npos);
  EXPECT_NE(send(nowhere, R"({"type":"export"})")
                .texts.at(0)["message"]
                .get<std::string>()
                .find("without --export"),
            std::string::npos);
}

// set-light keys the light's direction at a frame into the log (the saved
// log replays it), a light-keyed stroke then makes a light key; set-expression
// on a scene without that morph target, a zero direction and a point light are
// refused with nothing changed.
TEST_F(PaintProtocolTest, SetLightAndSetExpression) {
  auto painter = open();
  const Reply lit = send(*painter, R"({"type":"set-light","light":0,"frame":6,)"
                                   R"("direction":[0.2,-0.45,-0.8],"render":{"frame":6}})");
  ASSERT_EQ(lit.texts.size(), 2u) << lit.texts[0].dump();  // state, frame
  const json& frame = lit.texts[1];
  ASSERT_EQ(frame["type"], "frame");
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.2, -0.45, -0.8));
  EXPECT_NEAR(frame["light_directions"][0][0].get<double>(), d.x, 1e-12);
  EXPECT_NEAR(frame["light_directions"][0][2].get<double>(), d.z, 1e-12);
  const Reply painted =
      send(*painter, std::string(R"({"type":"paint","frame":6,)") + kDrag + "," +
                         R"("stroke":{"brush":"dark","radius":0.012,"band":0.012,"key":"light"}})");
  ASSERT_EQ(painted.texts.at(0)["type"], "applied") << painted.texts[0].dump();
  EXPECT_EQ(painted.texts[0]["record"]["key"], "light");
  EXPECT_EQ(painted.texts[0]["stroke"]["key"], "light");
  json state = stateOf(*painter);
  ASSERT_EQ(state["light_keys"].size(), 1u);
  EXPECT_EQ(state["light_keys"][0]["frame"], 6);
  EXPECT_TRUE(state["keyframes"].empty());
  EXPECT_TRUE(state["expressions"].empty());
  // saved, the log holds the light's key and replays to the same frame
  const Reply saved = send(*painter, R"({"type":"save"})");
  ASSERT_EQ(saved.texts.at(0)["type"], "saved") << saved.texts[0].dump();
  const edit::StrokeLog log = edit::loadStrokeLog(saved.texts[0]["path"].get<std::string>());
  ASSERT_TRUE(log.lights);
  ASSERT_EQ((*log.lights)[0].keys.size(), 1u);
  EXPECT_EQ((*log.lights)[0].keys[0].frame, 6);
  auto replayed = open(log);
  EXPECT_EQ(frameOf(*replayed, 6), frameOf(*painter, 6));

  const json before = stateOf(*painter);
  for (const char* bad :
       {R"({"type":"set-light","light":0,"frame":6,"direction":[0,0,0]})",
        R"({"type":"set-light","light":1,"frame":6,"direction":[0,0,-1]})",
        R"({"type":"set-expression","expression":"Angry","frame":0,"weight":1})",
        R"({"type":"set-expression","expression":"","frame":0,"weight":1})",
        R"({"type":"set-light","light":0,"frame":7,"direction":[-0.2,0.45,0.8]})"}) {
    const Reply r = send(*painter, bad);
    ASSERT_EQ(r.texts.size(), 1u) << bad;
    EXPECT_EQ(r.texts[0]["type"], "error") << bad;
  }
  EXPECT_EQ(stateOf(*painter), before);
  const Reply angry =
      send(*painter, R"({"type":"set-expression","expression":"Angry","frame":0,"weight":1})");
  EXPECT_NE(
      angry.texts[0]["message"].get<std::string>().find(
          R"(expressions[0].expression: no mesh has morph target "Angry" (the scene's morph targets: none))"),
      std::string::npos)
      << angry.texts[0].dump();
  const Reply opposite =
      send(*painter, R"({"type":"set-light","light":0,"frame":7,"direction":[-0.2,0.45,0.8]})");
  EXPECT_NE(opposite.texts[0]["message"].get<std::string>().find(
                "lights[0].keys[1].direction: is opposite"),
            std::string::npos)
      << opposite.texts[0].dump();
}

TEST_F(PaintProtocolTest, PickGivesTheSurfaceAndABrushCircleAroundIt) {
  auto painter = open();
  const Reply hit = send(*painter, R"({"type":"pick","frame":0,"uv":[0.4,0.37],"radius":0.012})");
  const json& p = hit.texts.at(0);
  ASSERT_TRUE(p["hit"].get<bool>()) << p.dump();
  EXPECT_EQ(p["target"], "LeePerrySmith");
  const auto& bary = p["barycentric"];
  EXPECT_NEAR(bary[0].get<double>() + bary[1].get<double>() + bary[2].get<double>(), 1.0, 1e-12);
  ASSERT_EQ(p["outline"].size(), 32u);
  // The circle surrounds the cursor: its uv centroid is near (0.4, 0.37) and
  // its points are within a few radii of it on screen.
  double cu = 0, cv = 0;
  for (const json& q : p["outline"]) {
    cu += q[0].get<double>() / 32.0;
    cv += q[1].get<double>() / 32.0;
  }
  EXPECT_NEAR(cu, 0.4, 0.01);
  EXPECT_NEAR(cv, 0.37, 0.01);
  const Reply miss = send(*painter, R"({"type":"pick","frame":0,"uv":[0.01,0.01]})");
  EXPECT_FALSE(miss.texts.at(0)["hit"].get<bool>());
}

TEST_F(PaintProtocolTest, BeforeAfterIsTheUneditedFrameBesideTheEditedOne) {
  auto painter = open();
  const std::string unedited = frameOf(*painter);
  send(*painter, std::string(R"({"type":"paint","frame":0,)") + kDrag + "," + kDark + "}");
  const std::string edited = frameOf(*painter);
  const Reply r = send(*painter, R"({"type":"render","frame":0,"view":"before-after"})");
  ASSERT_EQ(r.texts.at(0)["width"], 384);
  const std::string& both = r.frames.at(0);
  const std::size_t row = 192 * 4;
  for (std::size_t y = 0; y < 108; ++y) {
    ASSERT_EQ(both.compare(y * 2 * row, row, unedited, y * row, row), 0) << "row " << y;
    ASSERT_EQ(both.compare(y * 2 * row + row, row, edited, y * row, row), 0) << "row " << y;
  }
}

// --- frame encodings (docs/painter-protocol.md, "Frame encodings") ---

// The decoder twin of web/paint/client.js's decodeFrame, written from the
// protocol's text: 8-byte records, a little-endian uint32 count then R, G, B,
// A. Empty when the records do not make exactly `pixels` pixels.
std::string decodeRuns(const std::string& runs, std::size_t pixels) {
  std::string out;
  if (runs.size() % 8 != 0) return {};
  for (std::size_t k = 0; k < runs.size(); k += 8) {
    std::uint32_t count = 0;
    for (std::size_t b = 4; b-- > 0;)
      count = (count << 8) | static_cast<unsigned char>(runs[k + b]);
    if (count == 0 || out.size() / 4 + count > pixels) return {};
    for (std::uint32_t i = 0; i < count; ++i) out.append(runs, k + 4, 4);
  }
  return out.size() == pixels * 4 ? out : std::string{};
}

std::vector<std::uint8_t> bytesOf(const std::string& s) {
  return {s.begin(), s.end()};
}

TEST(FrameEncodingTest, RunsDecodeToTheSamePixels) {
  // Flat rows with a run crossing a row end, a single odd pixel; then a
  // one-pixel image.
  const std::size_t w = 7, h = 3;
  std::string image(w * h * 4, '\0');
  for (std::size_t i = 0; i < w * h; ++i) {
    const unsigned char tone = i < 9 ? 0x33 : (i == 12 ? 0xFE : 0x80);
    image[4 * i] = static_cast<char>(tone);
    image[4 * i + 1] = static_cast<char>(tone / 2);
    image[4 * i + 2] = static_cast<char>(i < 9 ? 1 : 2);
    image[4 * i + 3] = static_cast<char>(0xFF);
  }
  FrameEncoding used = FrameEncoding::Raw;
  const std::string runs = encodeFrame(bytesOf(image), FrameEncoding::Runs, used);
  EXPECT_EQ(used, FrameEncoding::Runs);
  EXPECT_EQ(encodingName(used), "runs");
  // 9 dark pixels (crossing the first row's end), 3 mid, the odd one, 8 mid.
  ASSERT_EQ(runs.size(), 4u * 8u);
  EXPECT_EQ(static_cast<unsigned char>(runs[0]), 9u);
  EXPECT_EQ(static_cast<unsigned char>(runs[8]), 3u);
  EXPECT_EQ(static_cast<unsigned char>(runs[16]), 1u);
  EXPECT_EQ(static_cast<unsigned char>(runs[24]), 8u);
  EXPECT_EQ(decodeRuns(runs, w * h), image);

  // One pixel is 4 bytes raw against an 8-byte run: it travels raw.
  const std::string one = encodeFrame(bytesOf(image.substr(48, 4)), FrameEncoding::Runs, used);
  EXPECT_EQ(used, FrameEncoding::Raw);
  EXPECT_EQ(one, image.substr(48, 4));
}

TEST(FrameEncodingTest, NoisyImagesAndRawRequestsTravelRaw) {
  // Every pixel differs from the next: runs would be twice the raw size.
  std::string noisy(64 * 4, '\0');
  for (std::size_t i = 0; i < noisy.size(); ++i) noisy[i] = static_cast<char>(i * 37 + 11);
  FrameEncoding used = FrameEncoding::Runs;
  EXPECT_EQ(encodeFrame(bytesOf(noisy), FrameEncoding::Runs, used), noisy);
  EXPECT_EQ(used, FrameEncoding::Raw);
  EXPECT_EQ(encodingName(used), "raw");
  std::string flat(64 * 4, '\x33');
  used = FrameEncoding::Runs;
  EXPECT_EQ(encodeFrame(bytesOf(flat), FrameEncoding::Raw, used), flat);
  EXPECT_EQ(used, FrameEncoding::Raw);
}

TEST_F(PaintProtocolTest, RunsFramesDecodeToTheRawFrame) {
  auto painter = open();
  send(*painter, std::string(R"({"type":"paint","frame":0,)") + kDrag + "," + kDark + "}");
  for (const char* view : {"toon", "before-after"}) {
    const std::string head = std::string(R"({"type":"render","frame":0,"view":")") + view + "\"";
    const Reply raw = send(*painter, head + "}");
    const Reply runs = send(*painter, head + R"(,"encoding":"runs"})");
    ASSERT_EQ(raw.frames.size(), 1u);
    ASSERT_EQ(runs.frames.size(), 1u);
    EXPECT_EQ(raw.texts.back()["encoding"], "raw");
    EXPECT_EQ(runs.texts.back()["encoding"], "runs");
    const std::size_t pixels = raw.texts.back()["width"].get<std::size_t>() *
                               raw.texts.back()["height"].get<std::size_t>();
    EXPECT_LT(runs.frames[0].size(), raw.frames[0].size() / 4) << view;
    EXPECT_EQ(decodeRuns(runs.frames[0], pixels), raw.frames[0]) << view;
  }
  // A paint's render asks for its frame the same way.
  const Reply undone = send(*painter, R"({"type":"undo","render":{"frame":0,"encoding":"runs"}})");
  ASSERT_EQ(undone.frames.size(), 1u);
  EXPECT_EQ(decodeRuns(undone.frames[0], 192 * 108), frameOf(*painter));
  const Reply bad = send(*painter, R"({"type":"render","frame":0,"encoding":"png"})");
  ASSERT_EQ(bad.texts.size(), 1u);
  EXPECT_NE(bad.texts[0]["message"].get<std::string>().find("render.encoding: must be"),
            std::string::npos)
      << bad.texts[0];
}

// --- state.brushes against the stroke-log reader ---

// A value the field's rule accepts (not its default, so that reading it back shows).
json acceptedValue(const json& rule) {
  if (rule.at("type") == "boolean") return false;
  const json& min = rule.at("min");
  const json& max = rule.at("max");
  if (rule.at("type") == "integer") return min.is_null() ? 2 : min.get<int>() + 1;
  if (!min.is_null() && !max.is_null())
    return min.get<double>() + (max.get<double>() - min.get<double>()) / 4;
  if (!min.is_null()) return min.get<double>() + 0.75;
  if (!max.is_null()) return max.get<double>() - 0.75;
  return -0.75;
}

// The Stroke member a field is kept in; none: a refine left to the log.
std::optional<double> storedValue(const edit::Stroke& stroke, const std::string& field) {
  if (field == "band") return stroke.band;
  if (field == "refine")
    return stroke.refine ? std::optional<double>(*stroke.refine ? 1.0 : 0.0) : std::nullopt;
  if (field == "magnitude") return stroke.magnitude;
  if (field == "strength") return stroke.strength;
  if (field == "iterations") return stroke.iterations;
  ADD_FAILURE() << "no such brush field: " << field;
  return std::nullopt;
}

// The message parseStroke refuses the stroke with, or "" when it reads it.
std::string refusal(const json& stroke) {
  try {
    edit::parseStroke(stroke.dump(), 0, "");
    return "";
  } catch (const Error& e) {
    return e.what();
  }
}

// The page builds its brush fields from state.brushes: every field listed for a
// brush reads back in range and is refused past each bound and with a wrong
// type; an omitted one takes the stated default or, when required, is missing;
// every field not listed is refused for that brush.
// The state says what the scene holds and how the shot sees it, as
// report.json's "scene" does; a new camera key is seen there.
TEST_F(PaintProtocolTest, StateCarriesTheSceneInfoOfTheShot) {
  edit::StrokeLog header = leeHeader();
  header.camera.reset();  // the default camera, framed on the head
  auto painter = open(header);
  const json info = stateOf(*painter).at("scene_info");
  EXPECT_EQ(
      info,
      json::parse(replay::sceneInfoJson(replay::describeScene(painter->session().shot())).dump()));
  EXPECT_EQ(info["targets"][0]["vertices"], scene_->primitive(scene_->instances[0]).vertexCount());
  EXPECT_EQ(info["camera"]["source"], "default");
  EXPECT_EQ(info["up_axis"]["axis"], "y");
  const Reply r = send(
      *painter,
      R"({"type":"set-camera","camera":{"eye":[2,1,10],"target":[0,0.6,0],"up":[0,1,0],"yfov":0.6}})");
  ASSERT_FALSE(r.texts.empty());
  EXPECT_EQ(r.texts.back().at("type"), "state") << r.texts.back();
  EXPECT_EQ(r.texts.back()["scene_info"]["camera"]["source"], "log");
}

TEST_F(PaintProtocolTest, StateBrushesAgreeWithWhatParseStrokeAccepts) {
  auto painter = open();
  const json brushes = stateOf(*painter).at("brushes");
  ASSERT_EQ(brushes.size(), edit::kBrushCount);
  const std::set<std::string> allFields = {"band", "refine", "magnitude", "strength", "iterations"};
  std::set<std::string> listedSomewhere;
  constexpr double kRadius = 0.25;
  for (std::size_t b = 0; b < brushes.size(); ++b) {
    const json& brush = brushes[b];
    const std::string name = brush.at("name");
    SCOPED_TRACE("brush " + name);
    EXPECT_EQ(name, edit::describe(static_cast<edit::Brush>(b)));
    EXPECT_EQ(brush.at("boundary"), edit::isBoundary(static_cast<edit::Brush>(b)));
    // A stroke of this brush with its required fields and `extra` (a null member: left out).
    json required = json::object();
    for (const json& rule : brush.at("fields"))
      if (rule.at("required")) required[rule.at("name").get<std::string>()] = acceptedValue(rule);
    const auto stroke = [&](const json& extra) {
      json s = {{"frame", 0}, {"brush", name}, {"radius", kRadius}};
      s.update(required);
      for (const auto& [key, value] : extra.items())
        if (value.is_null())
          s.erase(key);
        else
          s[key] = value;
      s["samples"] = json::array({{{"vertex", 0}}});
      return s;
    };
    std::set<std::string> listed;
    for (const json& rule : brush.at("fields")) {
      const std::string field = rule.at("name");
      SCOPED_TRACE("field " + field);
      EXPECT_TRUE(allFields.count(field));
      listed.insert(field);
      listedSomewhere.insert(field);
      const std::string at = "strokes[0]." + field + ": ";
      const json accepted = acceptedValue(rule);
      const edit::Stroke read = edit::parseStroke(stroke({{field, accepted}}).dump(), 0, "");
      EXPECT_EQ(storedValue(read, field),
                accepted.is_boolean() ? double(accepted.get<bool>()) : accepted.get<double>());
      EXPECT_NE(refusal(stroke({{field, "x"}})).find(at + "must be"), std::string::npos);
      for (const char* end : {"min", "max"}) {
        if (!rule.contains(end) || rule.at(end).is_null()) continue;
        const double bound = rule.at(end).get<double>();
        const double step = rule.at("type") == "integer" ? 1.0 : 0.5;
        const bool exclusive = rule.at(std::string(end) + "_exclusive");
        // Just past the bound: the bound itself when it is out of range.
        double past = bound;
        if (!exclusive) past += std::string_view(end) == "min" ? -step : step;
        EXPECT_NE(refusal(stroke({{field, past}})).find(at + "must be"), std::string::npos)
            << end << " " << past;
        if (!exclusive) {
          EXPECT_EQ(refusal(stroke({{field, bound}})), "") << end << " " << bound;
        }
      }
      if (rule.at("type") == "integer") {
        EXPECT_NE(refusal(stroke({{field, accepted.get<double>() + 0.5}}))
                      .find(at + "must be an integer"),
                  std::string::npos);
      }
      const json omitted = stroke({{field, nullptr}});
      const json& fallback = rule.at("default");
      if (rule.at("required")) {
        EXPECT_TRUE(fallback.is_null());
        EXPECT_EQ(refusal(omitted), at + "required field is missing");
        continue;
      }
      const edit::Stroke defaulted = edit::parseStroke(omitted.dump(), 0, "");
      if (fallback == "radius")
        EXPECT_EQ(storedValue(defaulted, field), kRadius);
      else if (fallback == "log.refine")
        EXPECT_FALSE(storedValue(defaulted, field).has_value());
      else
        EXPECT_EQ(storedValue(defaulted, field), fallback.get<double>());
    }
    for (const std::string& field : allFields) {
      if (listed.count(field)) continue;
      EXPECT_NE(refusal(stroke({{field, 1}})).find("strokes[0]." + field + ": does not apply to"),
                std::string::npos)
          << field;
    }
  }
  EXPECT_EQ(listedSomewhere, allFields);
}

// --- the request guard ---

Request get(std::string_view target, std::string_view host = "127.0.0.1:8123",
            std::string_view origin = "") {
  Request r;
  r.method = "GET";
  r.target = target;
  r.host = host;
  r.origin = origin;
  return r;
}

TEST(PaintGuardTest, ServesTheTableToTheTokenAndRefusesTheRest) {
  const std::string token(32, 'a');
  const Guard guard(token, {"127.0.0.1", "localhost", "::1"}, 8123);
  const std::string base = "/" + token + "/";
  EXPECT_EQ(guard.check(get(base)).file->path, "");
  EXPECT_EQ(guard.check(get(base + "paint/paint.js?v=1")).file->path, "paint/paint.js");
  EXPECT_EQ(guard.check(get(base + "common/view.js")).file->contentType,
            "text/javascript; charset=utf-8");
  EXPECT_EQ(guard.check(get(base + "paint.css", "localhost:8123", "http://localhost:8123")).status,
            200);
  EXPECT_EQ(guard.check(get(base, "[::1]:8123")).status, 200);
  // Request holds views: keep the targets alive while it is used.
  const std::string wsPath = base + "ws", jsPath = base + "paint/paint.js";
  Request ws = get(wsPath, "127.0.0.1:8123", "http://127.0.0.1:8123");
  ws.upgrade = true;
  EXPECT_TRUE(guard.check(ws).webSocket);

  EXPECT_EQ(guard.check(get("/")).status, 403);                               // no token
  EXPECT_EQ(guard.check(get("/" + std::string(32, 'b') + "/")).status, 403);  // wrong token
  EXPECT_EQ(guard.check(get("/" + token)).status, 403);                       // no slash after
  EXPECT_EQ(guard.check(get(base, "evil.example:8123")).status, 403);         // rebinding
  EXPECT_EQ(guard.check(get(base, "")).status, 403);
  EXPECT_EQ(guard.check(get(base, "127.0.0.1:8123", "http://evil.example")).status, 403);
  EXPECT_EQ(guard.check(get(base, "127.0.0.1:8123", "https://127.0.0.1:8123")).status, 403);
  EXPECT_EQ(guard.check(get(base + "../etc/passwd")).status, 404);
  EXPECT_EQ(guard.check(get(base + "%2e%2e/paint.js")).status, 404);
  EXPECT_EQ(guard.check(get(base + "web/paint/paint.js")).status, 404);
  EXPECT_EQ(guard.check(get(base + "ws")).status, 426);  // not an upgrade
  Request post = get(base);
  post.method = "POST";
  EXPECT_EQ(guard.check(post).status, 405);
  Request body = get(base);
  body.bodyBytes = 10;
  EXPECT_EQ(guard.check(body).status, 413);
  Request wsElsewhere = get(jsPath);
  wsElsewhere.upgrade = true;
  EXPECT_EQ(guard.check(wsElsewhere).status, 404);
}

TEST(PaintGuardTest, LoopbackNamesPassAtAnyPortForAForwardedPort) {
  // ssh -L 8080:127.0.0.1:8123: the browser names the forward's port.
  const std::string token(32, 'a');
  const std::string base = "/" + token + "/";
  const Guard guard(token, {"127.0.0.1", "localhost", "::1"}, 8123);
  for (const char* host : {"localhost:8080", "127.0.0.1:9999", "[::1]:1", "localhost"})
    EXPECT_EQ(guard.check(get(base, host)).status, 200) << host;
  const std::string wsPath = base + "ws";
  Request ws = get(wsPath, "localhost:8080", "http://localhost:8080");
  ws.upgrade = true;
  EXPECT_TRUE(guard.check(ws).webSocket);
  // Rebinding still needs a foreign name, and gets none through.
  for (const char* host : {"evil.example:8080", "localhost.evil.example:8080", "localhost:80x",
                           "localhost:123456", "127.0.0.1:", "127.0.0.2:8123", "localhost8080"})
    EXPECT_EQ(guard.check(get(base, host)).status, 403) << host;
  EXPECT_EQ(guard.check(get(base, "localhost:8080", "http://evil.example:8080")).status, 403);
  EXPECT_NE(
      guard.check(get(base, "evil.example:8080")).reason.find("or a loopback name at any port"),
      std::string::npos);
  // A server on another address answers to its own name and port only.
  const Guard lan(token, {"192.168.1.5"}, 8123);
  EXPECT_EQ(lan.check(get(base, "192.168.1.5:8123")).status, 200);
  EXPECT_EQ(lan.check(get(base, "192.168.1.5:8080")).status, 403);
  EXPECT_EQ(lan.check(get(base, "localhost:8123")).status, 403);
}

TEST(PaintGuardTest, TokensAreRandomHex) {
  const std::string a = randomToken(), b = randomToken();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_NE(a, b);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
}

}  // namespace
}  // namespace locshade::paint
