#pragma once
// report.json (every stroke, every frame, totals) and the edited-scene export.
#include <filesystem>
#include <string>

#include "replay/replay.h"
#include "session/offset_store.h"
#include "session/shot.h"

namespace locshade::replay {

// The report as JSON text (documented in README.md, "report.json").
std::string reportJson(const ReplayResult& result, const ReplayOptions& options);

// The input scene plus the edits as vertex attributes and extras (README,
// "Edited scene export"), written atomically as .glb.
void writeEditedScene(const std::filesystem::path& path, const scene::Scene& scene,
                      const session::Shot& shot, const session::OffsetStore& offsets);

}  // namespace locshade::replay
