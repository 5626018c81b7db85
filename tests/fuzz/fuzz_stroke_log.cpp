// libFuzzer target: edit::parseStrokeLog on arbitrary bytes. A locshade::Error
// is the expected answer to a bad log; any other exception, a crash or a
// sanitizer report is a finding. A log that parses is also evaluated (light
// and camera keys at a few frames), as the replay would.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "edit/stroke_log.h"
#include "error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // LOCSHADE_FUZZ_VERBOSE=1: say whether each input loaded, and why not (for seeds).
  static const bool verbose = std::getenv("LOCSHADE_FUZZ_VERBOSE") != nullptr;
  const std::string_view json(reinterpret_cast<const char*>(data), size);
  try {
    const locshade::edit::StrokeLog log = locshade::edit::parseStrokeLog(json, "fuzz.json");
    for (const double frame : {-1.0, 0.0, 0.5, 24.0, 1e9}) {
      if (log.lights) {
        for (const auto& light : *log.lights) (void)locshade::edit::lightValueAt(light, frame);
      }
      if (log.camera) (void)locshade::edit::cameraAt(*log.camera, frame);
    }
  } catch (const locshade::Error& e) {
    if (verbose) std::fprintf(stderr, "Error: %s\n", e.what());
    return 0;
  }
  if (verbose) std::fprintf(stderr, "loaded\n");
  return 0;
}
