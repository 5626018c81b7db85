#pragma once
// The painter's protocol (README.md, "The painter's protocol"): one JSON text message in,
// its replies out, as session calls. It owns no editing logic: strokes go to
// session::Session::apply exactly as a log's would (the painter's saved log
// replays bit for bit), frames come from Session::render. No sockets here:
// the server (server.h) carries the messages, tests call handle() directly.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "edit/stroke_log.h"
#include "gpu/context.h"
#include "scene/scene.h"
#include "session/session.h"

namespace locshade::paint {

// One WebSocket message: JSON text, or a frame's pixels.
struct Outgoing {
  bool binary = false;
  std::string data;
};

struct PainterSettings {
  std::filesystem::path scenePath;                  // for messages and the state's "scene"
  std::optional<std::filesystem::path> logPath;     // save writes here (--log)
  std::optional<std::filesystem::path> exportPath;  // export writes here (--export)
  session::SessionSettings session;
  // Frames on the page's timeline (--frames); nullopt: the animation's
  // frames, or kStaticTimelineFrames for a scene without animation. Always
  // extended to cover the log's strokes.
  std::optional<int> frames;
  // Called with each validation-layer message a request produced (--validation).
  std::function<void(const std::string&)> onValidationMessage;
};

// Messages larger than this are refused by the server before they are read
// (a stroke of kMaxSamplesPerStroke points is about 4 MB of JSON; the page's
// strokes are a few kilobytes).
// A scene without animation still has a timeline, so offsets can be
// keyframed (the paper animates shading between keyframes on any mesh):
// 2 s at the default 24 fps. Later frames hold the rest pose.
inline constexpr int kStaticTimelineFrames = 48;

inline constexpr std::size_t kMaxMessageBytes = std::size_t{4} << 20;

class Painter {
 public:
  // Opens a session on `scene` (which outlives the painter) with `log`'s
  // settings and applies its strokes one by one; throws locshade::Error
  // naming the log (settings.logPath) and the stroke that does not apply.
  Painter(gpu::Context& context, const scene::Scene& scene, const edit::StrokeLog& log,
          PainterSettings settings);
  ~Painter();
  Painter(const Painter&) = delete;
  Painter& operator=(const Painter&) = delete;

  // Handles one text message. A message that is refused (bad JSON, an
  // unknown field, a stroke the session refuses, nothing to undo) gets one
  // "error" reply and changes nothing; this never throws for bad input.
  std::vector<Outgoing> handle(std::string_view message);

  session::Session& session() { return *session_; }
  std::size_t validationMessages() const { return validationMessages_; }

 private:
  struct Request;
  struct RenderSpec {
    int frame = 0;
    int view = 0;  // a replay::View
    std::optional<render::CameraState> camera;
  };
  std::vector<Outgoing> dispatch(const Request& request);
  nlohmann::ordered_json stateJson() const;
  void extendTimeline();
  std::optional<RenderSpec> readRender(const Request& request) const;
  void renderInto(const Request& request, const std::optional<RenderSpec>& spec,
                  std::vector<Outgoing>& out);
  void countValidationMessages();
  // `request` names the message in a refusal.
  void reopen(edit::StrokeLog header, const std::string& request);
  std::vector<edit::LightSpec> logLights(const session::Shot& shot) const;
  nlohmann::ordered_json expressionNames() const;

  gpu::Context& context_;
  const scene::Scene& scene_;
  PainterSettings settings_;
  edit::StrokeLog header_;  // the log's settings (strokes empty)
  std::unique_ptr<session::Session> session_;
  std::string savedLog_;  // the log text last saved or loaded ("" : not on disk)
  std::size_t validationMessages_ = 0;
  int frames_ = 1;  // the timeline's length
};

// An "error" reply (for a message refused before it was read: binary, too large).
std::string errorReply(std::string_view request, std::string_view message);

}  // namespace locshade::paint
