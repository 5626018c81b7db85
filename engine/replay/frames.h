#pragma once
// Which frames a replay renders (--frames).
#include <string_view>
#include <vector>

namespace locshade::replay {

struct FrameSelection {
  enum class Kind { All, Keys, Range };
  Kind kind = Kind::All;
  int first = 0;  // Range: inclusive
  int last = 0;   // Range: inclusive
  int step = 1;   // Range: >= 1
};

// Parses "all", "keys", "A-B", "A-B:step" or "A" (one frame). Throws
// locshade::Error ("--frames: ... got '...'") on anything else.
FrameSelection parseFrames(std::string_view text);

// The frames to render, ascending: every frame of the shot (All), the
// keyframes (Keys), or the range (frames past the animation's end are held
// poses and allowed).
std::vector<int> selectFrames(const FrameSelection& selection, int frameCount,
                              const std::vector<int>& keyframes);

}  // namespace locshade::replay
