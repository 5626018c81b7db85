#pragma once
// report.json (every stroke, every frame, totals) and the edited-scene export.
#include <filesystem>
#include <string>

#include "replay/editor.h"
#include "replay/replay.h"
#include "replay/shot.h"

namespace locshade::replay {

// The report as JSON text (documented in README.md, "report.json").
std::string reportJson(const ReplayResult& result, const ReplayOptions& options);

// The input scene plus the edits as vertex attributes and extras (README,
// "Edited scene export"), written atomically as .glb.
void writeEditedScene(const std::filesystem::path& path, const scene::Scene& scene,
                      const Shot& shot, const Editor& editor);

}  // namespace locshade::replay
