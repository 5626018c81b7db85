#include "replay/frames.h"

#include <charconv>
#include <string>

#include "edit/stroke_log.h"
#include "error.h"

namespace locshade::replay {
namespace {

using edit::kMaxFrame;  // beyond any shot; keeps A-B arithmetic safe

int parseInt(std::string_view text, std::string_view whole) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < 0 || value > kMaxFrame)
    throw Error("--frames: expected all, keys, A, A-B or A-B:step with frames 0.." +
                std::to_string(kMaxFrame) + ", got '" + std::string(whole) + "'");
  return value;
}

}  // namespace

FrameSelection parseFrames(std::string_view text) {
  FrameSelection s;
  if (text == "all") return s;
  if (text == "keys") {
    s.kind = FrameSelection::Kind::Keys;
    return s;
  }
  s.kind = FrameSelection::Kind::Range;
  std::string_view range = text;
  if (const auto colon = text.find(':'); colon != std::string_view::npos) {
    range = text.substr(0, colon);
    s.step = parseInt(text.substr(colon + 1), text);
    if (s.step < 1) throw Error("--frames: step must be >= 1, got '" + std::string(text) + "'");
  }
  if (const auto dash = range.find('-'); dash != std::string_view::npos) {
    s.first = parseInt(range.substr(0, dash), text);
    s.last = parseInt(range.substr(dash + 1), text);
  } else {
    s.first = s.last = parseInt(range, text);
  }
  if (s.last < s.first)
    throw Error("--frames: the range ends before it starts, got '" + std::string(text) + "'");
  return s;
}

std::vector<int> selectFrames(const FrameSelection& selection, int frameCount,
                              const std::vector<int>& keyframes) {
  std::vector<int> frames;
  switch (selection.kind) {
    case FrameSelection::Kind::All:
      for (int f = 0; f < frameCount; ++f) frames.push_back(f);
      break;
    case FrameSelection::Kind::Keys:
      frames = keyframes;
      break;
    case FrameSelection::Kind::Range:
      for (int f = selection.first; f <= selection.last; f += selection.step) frames.push_back(f);
      break;
  }
  return frames;
}

}  // namespace locshade::replay
