#pragma once
// report.json (every stroke, every frame, totals) and the edited-scene export.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "bake/face_map.h"
#include "bake/mtoon.h"
#include "replay/replay.h"
#include "session/offset_store.h"
#include "session/shot.h"

namespace locshade::replay {

// The report as JSON text (docs/report-json.md).
std::string reportJson(const ReplayResult& result, const ReplayOptions& options);

// Whether an --export path asks for the JSON form (.gltf + .bin).
bool isGltfJsonPath(const std::filesystem::path& path);

// What makes two runs render the same frames (report.json "identity"): the
// inputs' SHA-256 and every setting that changes pixels.
nlohmann::json frameIdentity(const ReplayOptions& options, const ReplayResult& result);

// --background as written: "transparent", "#rrggbb" or "#rrggbbaa".
std::string describeBackground(const glm::vec4& srgb);
// --frames as written: "all", "keys", "A", "A-B" or "A-B:step".
std::string describeFrames(const FrameSelection& frames);

// One stroke's record as report.json's "strokes" entries hold it (the
// painter sends the same object).
nlohmann::json strokeJson(const session::StrokeRecord& record);

// The input scene plus the edits as vertex attributes and extras (docs/export-metadata.md), written
// atomically: one .glb, or, when `path` ends in .gltf (any case), the JSON with its buffer in a
// .bin of the same name beside it (images embedded in that buffer either way). With `mtoon`, the
// baked materials too (replay/export_mtoon.h); with `faceMap`, its images and
// extras.locshade.face_map (replay/export_face_map.h).
void writeEditedScene(const std::filesystem::path& path, const scene::Scene& scene,
                      const session::Shot& shot, const session::OffsetStore& offsets,
                      const bake::MToonBake* mtoon = nullptr,
                      const bake::FaceMap* faceMap = nullptr);

}  // namespace locshade::replay
