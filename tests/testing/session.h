#pragma once
// Settings for session tests: small frames, 16:9 as the sample logs' screen
// samples assume (a stroke's screen points resolve the same at any 16:9 size).
#include "session/session.h"

namespace locshade::testing {

inline session::SessionSettings smallFrames() {
  session::SessionSettings s;
  s.render.width = 128;
  s.render.height = 72;
  return s;
}

}  // namespace locshade::testing
