#pragma once
// Where an --export may write (locshade-replay and locshade-paint): never
// over one of the run's inputs (an export named like the scene once
// overwrote it, and the painter's next export re-reads the scene), and over
// an existing file only when that file is an earlier export (its JSON has
// extras.locshade) or the user says --overwrite.
#include <filesystem>
#include <string>
#include <vector>

namespace locshade::replay {

struct ExportInput {
  std::string what;  // "the scene", "the stroke log (--log)"
  std::filesystem::path path;
};

// Throws locshade::Error naming `option` (e.g. "--export"), the path and
// why: it is one of `inputs` (refused even with overwrite), or an existing
// file (for a .gltf export, also the .bin written beside it) that is not a
// locshade export and `overwrite` is false.
void checkExportTarget(const std::string& option, const std::filesystem::path& path,
                       const std::vector<ExportInput>& inputs, bool overwrite);

// Whether `file` is a glTF or GLB whose JSON has extras.locshade at the root
// or in a scene (what every export writes, docs/export-metadata.md). False
// for anything unreadable or malformed.
bool isLocshadeExport(const std::filesystem::path& file);

}  // namespace locshade::replay
