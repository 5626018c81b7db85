#pragma once
// The painter's protocol (docs/painter-protocol.md): one JSON text message
// in, its replies out, as calls of the editing session. It is a thin
// adapter: a table of message types, each with the fields it takes and a
// short handler that reads them and calls session::Session (strokes go to
// Session::apply exactly as a log's would, so the painter's saved log
// replays bit for bit; frames come from Session::render). No sockets here:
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
  // The session's settings; `timeline` is the page's (--frames).
  session::SessionSettings session;
  // Called with each validation-layer message a request produced (--validation).
  std::function<void(const std::string&)> onValidationMessage;
};

// Messages larger than this are refused by the server before they are read
// (a stroke of kMaxSamplesPerStroke points is about 4 MB of JSON; the page's
// strokes are a few kilobytes).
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

  const session::Session& session() const { return *session_; }
  std::size_t validationMessages() const { return validationMessages_; }

 private:
  struct Request;
  struct RenderSpec;
  class Replies;
  // One message type: the fields it takes (besides type and id) and its handler.
  struct Handler {
    std::string type;
    std::vector<std::string> fields;
    void (Painter::*handle)(const Request&, Replies&);
  };
  static const std::vector<Handler>& handlers();

  void onHello(const Request&, Replies&);
  void onRender(const Request&, Replies&);
  void onPick(const Request&, Replies&);
  void onPaint(const Request&, Replies&);
  void onApply(const Request&, Replies&);
  void onUndo(const Request&, Replies&);
  void onRedo(const Request&, Replies&);
  void onSetCamera(const Request&, Replies&);
  void onSetLight(const Request&, Replies&);
  void onSetExpression(const Request&, Replies&);
  void onSave(const Request&, Replies&);
  void onExport(const Request&, Replies&);

  std::vector<Outgoing> dispatch(Request& request);
  // A stroke in the stroke log's JSON, applied; replies applied, state, frame.
  void applyStroke(const std::string& strokeText, const Request& request, Replies& replies);
  // The reply every change sends: the state, then the frame its "render" asks for.
  void changed(const Request& request, Replies& replies);
  nlohmann::ordered_json stateJson() const;
  std::optional<RenderSpec> readRender(const Request& request) const;
  void renderInto(const RenderSpec& spec, Replies& replies);
  int frameIn(const nlohmann::json& value, const std::string& path) const;
  void countValidationMessages();

  gpu::Context& context_;
  const scene::Scene& scene_;
  PainterSettings settings_;
  std::unique_ptr<session::Session> session_;
  std::string savedLog_;  // the log text last saved or loaded ("" : not on disk)
  // The state's "scene_info" (replay::sceneInfoJson), made when the shot is
  // (at start, and when a key track reopens it): a pass over the meshes.
  nlohmann::ordered_json sceneInfo_;
  std::size_t validationMessages_ = 0;
};

// An "error" reply (for a message refused before it was read: binary, too large).
std::string errorReply(std::string_view request, std::string_view message);

}  // namespace locshade::paint
