#pragma once
// The MToon bake's part of the export (docs/mtoon.md): each baked
// material gets VRMC_materials_mtoon (merged into one it already has, so a
// VRM 1.0 input keeps its own settings but the shading shift), its
// shading-shift texture as an embedded PNG, and the bake's numbers go into
// extras.locshade.mtoon.
#include <string>

#include <nlohmann/json.hpp>

#include "bake/mtoon.h"
#include "io/glb.h"

namespace locshade::replay {

// Adds the materials' extensions, images, textures and sampler to `gltf`
// (the export's JSON, its buffers already merged into `bin`).
void addMToonMaterials(nlohmann::json& gltf, io::BinBuilder& bin, const bake::MToonBake& bake);

// extras.locshade.mtoon and report.json's "mtoon": frame, size, encoding and
// per material the factors, range and quantisation.
nlohmann::json mtoonJson(const bake::MToonBake& bake);
// The same with the bake's time (report.json only: the export stays the same
// bytes run to run).
nlohmann::json mtoonReportJson(const bake::MToonBake& bake);

}  // namespace locshade::replay
