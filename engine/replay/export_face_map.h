#pragma once
// What the face-map bake writes (docs/face-map.md): the map's PNGs and the
// JSON that states its convention, as files in the output folder, and in an
// --export the same PNGs as images of the .glb with the JSON in
// extras.locshade.face_map naming them.
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "bake/face_map.h"
#include "io/glb.h"

namespace locshade::replay {

// The convention and what the bake found, without file or image names
// (face-map.json and extras.locshade.face_map add theirs); report.json's
// face_map adds the bake's ms.
nlohmann::json faceMapJson(const bake::FaceMap& map);
nlohmann::json faceMapReportJson(const bake::FaceMap& map);

// The files of a face map in `dir`: face-map.png (the right map, or the one
// mirrored map), face-map-left.png (two maps only), face-map-flags.png (for
// people), face-map-mask.png (the flag bits, for tools) and face-map.json,
// each written atomically; returns their paths.
std::vector<std::filesystem::path> writeFaceMapFiles(const std::filesystem::path& dir,
                                                     const bake::FaceMap& map);

// Adds the maps and the mask to `gltf` as PNG images in `bin`;
// returns extras.locshade.face_map, faceMapJson with their image indices.
nlohmann::json addFaceMapImages(nlohmann::json& gltf, io::BinBuilder& bin,
                                const bake::FaceMap& map);

}  // namespace locshade::replay
