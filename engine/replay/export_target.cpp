#include "replay/export_target.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "error.h"
#include "replay/report.h"
#include "scene/load.h"
#include "text.h"

namespace locshade::replay {
namespace {

namespace fs = std::filesystem;

// The JSON text of a .gltf, or a .glb's JSON chunk; empty when unreadable.
std::string gltfJsonText(const fs::path& file) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec || size > scene::kMaxFileBytes) return {};
  std::ifstream in(file, std::ios::binary);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size))) return {};
  if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0) return bytes;
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, sizeof length);
  if (length > bytes.size() - 20) return {};
  return bytes.substr(20, length);
}

bool hasLocshadeExtras(const nlohmann::json& j) {
  if (!j.is_object()) return false;
  const auto extras = j.find("extras");
  return extras != j.end() && extras->is_object() && extras->contains("locshade") &&
         (*extras)["locshade"].is_object();
}

bool sameFile(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;
}

}  // namespace

bool isLocshadeExport(const fs::path& file) {
  const std::string text = gltfJsonText(file);
  if (text.empty()) return false;
  // Depth-limited, as the loader reads glTF (nlohmann recurses).
  const auto limit = [](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
    return depth <= scene::kMaxJsonDepth;
  };
  const nlohmann::json doc = nlohmann::json::parse(text, limit, false);
  if (doc.is_discarded() || !doc.is_object()) return false;
  if (hasLocshadeExtras(doc)) return true;
  const auto scenes = doc.find("scenes");
  if (scenes == doc.end() || !scenes->is_array()) return false;
  for (const nlohmann::json& s : *scenes)
    if (hasLocshadeExtras(s)) return true;
  return false;
}

void checkExportTarget(const std::string& option, const fs::path& path,
                       const std::vector<ExportInput>& inputs, bool overwrite) {
  const std::string named = option + " " + quote(path.string(), 200);
  std::vector<fs::path> written{path};
  if (isGltfJsonPath(path)) written.push_back(fs::path(path).replace_extension(".bin"));
  for (const fs::path& file : written) {
    std::error_code ec;
    if (!fs::exists(file, ec)) continue;
    for (const ExportInput& input : inputs)
      if (sameFile(file, input.path))
        throw Error(named + ": " +
                    (file == path ? "is " : "would write " + quote(file.string(), 200) + ", ") +
                    input.what + " (" + quote(input.path.string(), 200) +
                    "): an export never overwrites an input; choose another path");
  }
  if (overwrite) return;
  std::error_code ec;
  const bool exists = fs::exists(path, ec);
  if (exists && !isLocshadeExport(path))
    throw Error(named +
                ": the file exists and is not a locshade export (no extras.locshade); pass "
                "--overwrite to replace it, or choose another path");
  if (written.size() > 1 && !exists && fs::exists(written[1], ec))
    throw Error(named + ": " + quote(written[1].string(), 200) +
                " exists beside it and belongs to no locshade export; pass --overwrite to "
                "replace it, or choose another path");
}

}  // namespace locshade::replay
