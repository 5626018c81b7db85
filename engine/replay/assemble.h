#pragma once
// The assemble step of a render-farm split (docs/farm.md): a reader of what
// the chunks (runReplay with ReplayOptions::chunk) wrote into one folder.
// It checks that every frame of the shot's range is there and is the very
// file a chunk of that one shot recorded (its SHA-256 in the chunk's
// report), merges the chunk reports into DIR/report.json, and writes the
// --export / --bake outputs once.
//
// The export comes from replaying the strokes once more here (runReplay with
// no frames and no report), not from a chunk marked as its owner: every
// chunk stays the same command, so any chunk can be retried or re-split; the
// export is written only after every frame checked out, so a failed shot
// leaves none; and the edited scene is made by the one path every run uses.
// The cost is one chunk's start-up (load, strokes) on the assemble worker.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bake/mtoon.h"
#include "gpu/context.h"
#include "replay/frames.h"
#include "replay/replay.h"

namespace locshade::replay {

struct AssembleOptions {
  std::filesystem::path dir;  // the folder the chunks wrote (their -o)
  // The shot's frames, as one run of the whole shot would take --frames:
  // all (default: frame_count from the chunk reports), keys, A-B, A-B:step.
  FrameSelection frames;
  std::optional<std::filesystem::path> exportPath;  // the edited scene, written once
  std::optional<bake::MToonOptions> mtoon;          // --bake mtoon; needs exportPath
  // The log and scene the export replays; their SHA-256 must be the chunks'.
  // Unset: the paths the chunk reports record (a farm's path mapping may
  // make those wrong here: pass them).
  std::optional<std::filesystem::path> strokes, scene;
  std::string device;  // for the export's replay
  gpu::Validation validation = gpu::Validation::Off;
  bool strict = false;  // every warning is an error (Kind::InvalidInput)
  std::function<void(const std::string&)> onWarning;
};

// One chunk whose frames went into the assembled shot.
struct AssembledChunk {
  std::filesystem::path report;  // DIR/report.A-B.json
  std::string frames;            // its --frames
  std::size_t framesUsed = 0;    // frames of the shot taken from it
  std::string device;            // the device it rendered on
  double totalMs = 0.0;          // its run's wall time (its totals.total_ms)
};

struct AssembleResult {
  std::size_t frames = 0;  // frames checked and merged
  std::vector<AssembledChunk> chunks;
  std::vector<std::string> warnings;           // also sent to onWarning
  std::optional<ReplayResult> exportRun;       // with exportPath: the replay that wrote it
  std::size_t temporariesRemoved = 0;          // of killed chunks (".tmp-*")
  std::vector<std::filesystem::path> outputs;  // the export's files, then DIR/report.json
  double verifyMs = 0.0, exportMs = 0.0, totalMs = 0.0;
};

// Checks, merges, exports. Refuses with locshade::Error (Kind::InvalidInput)
// before writing anything when: the folder has no chunk report; its chunk
// reports are of more than one shot (different identity or locshade
// version: the message names the reports of each and what differs); a frame
// of the range is missing, has no chunk report (its chunk failed, was killed
// or is still running) or is not the file its chunk recorded (another run
// wrote it); the message names those frames. The export's log or scene not
// being the chunks' (SHA-256) is refused the same way. Writes the export
// (atomically, by runReplay), then DIR/report.json (atomically), then
// removes temporaries that killed chunks left (io/atomic_file.h; every
// chunk has finished when the farm runs this step).
AssembleResult assemble(const AssembleOptions& options);

}  // namespace locshade::replay
