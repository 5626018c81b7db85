#include "scene/load_format.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <string_view>

namespace locshade::scene::detail {
namespace {

struct Format {
  std::string_view name;       // "a Wavefront OBJ file"
  std::string_view extension;  // ".obj"
  std::string_view convert;    // how to make a .glb of it
};

constexpr std::array<Format, 8> kFormats{{
    {"a Wavefront OBJ file", ".obj",
     "convert it, e.g. with obj2gltf (npx obj2gltf -i model.obj -o model.glb) or in Blender "
     "(File > Import > Wavefront (.obj), then File > Export > glTF 2.0)"},
    {"an FBX file", ".fbx",
     "convert it, e.g. with FBX2glTF (FBX2glTF --binary -i model.fbx -o model) or in Blender "
     "(File > Import > FBX, then File > Export > glTF 2.0)"},
    {"an STL file", ".stl",
     "convert it, e.g. in Blender (File > Import > STL, then File > Export > glTF 2.0)"},
    {"a PLY file", ".ply",
     "convert it, e.g. in Blender (File > Import > Stanford PLY, then File > Export > glTF 2.0)"},
    {"a COLLADA file", ".dae",
     "convert it, e.g. with COLLADA2GLTF (COLLADA2GLTF-bin -i model.dae -o model.glb)"},
    {"a Blender file", ".blend", "export it from Blender (File > Export > glTF 2.0)"},
    {"a USD file", ".usd",
     "convert it, e.g. in Blender (File > Import > Universal Scene Description, then File > "
     "Export > glTF 2.0)"},
    {"an Alembic file", ".abc",
     "convert it, e.g. in Blender (File > Import > Alembic, then File > Export > glTF 2.0)"},
}};

bool startsWith(std::span<const unsigned char> bytes, std::string_view prefix) {
  return bytes.size() >= prefix.size() &&
         std::memcmp(bytes.data(), prefix.data(), prefix.size()) == 0;
}

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// The first line that is not blank or a # comment starts with an OBJ
// statement ("v ", "vn", "f ", "o ", "mtllib", ...).
bool looksLikeObj(std::span<const unsigned char> bytes) {
  std::string_view text(reinterpret_cast<const char*>(bytes.data()),
                        std::min<std::size_t>(bytes.size(), 4096));
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view{} : text.substr(end + 1);
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    if (line.empty() || line.front() == '\r') continue;
    if (line.front() == '#') continue;
    for (std::string_view word : {"v ", "vn ", "vt ", "f ", "o ", "g ", "s ", "mtllib ", "usemtl "})
      if (line.starts_with(word)) return true;
    return false;
  }
  return false;
}

const Format* byContent(std::span<const unsigned char> bytes) {
  if (startsWith(bytes, "Kaydara FBX Binary") || startsWith(bytes, "; FBX")) return &kFormats[1];
  if (startsWith(bytes, "ply\n") || startsWith(bytes, "ply\r\n")) return &kFormats[3];
  if (startsWith(bytes, "BLENDER")) return &kFormats[5];
  if (startsWith(bytes, "#usda") || startsWith(bytes, "PXR-USDC")) return &kFormats[6];
  if (startsWith(bytes, "<?xml") || startsWith(bytes, "<COLLADA")) {
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()),
                                std::min<std::size_t>(bytes.size(), 1024));
    if (text.find("COLLADA") != std::string_view::npos) return &kFormats[4];
  }
  if (startsWith(bytes, "solid ")) return &kFormats[2];
  if (looksLikeObj(bytes)) return &kFormats[0];
  return nullptr;
}

}  // namespace

std::optional<std::string> otherFormatProblem(std::span<const unsigned char> bytes,
                                              const std::filesystem::path& file) {
  if (startsWith(bytes, "glTF")) return std::nullopt;  // GLB
  // JSON (a .gltf) starts with '{' after optional whitespace and a UTF-8 BOM.
  std::size_t first = startsWith(bytes, "\xEF\xBB\xBF") ? 3 : 0;
  while (first < bytes.size() && std::isspace(bytes[first])) ++first;
  if (first < bytes.size() && bytes[first] == '{') return std::nullopt;
  const Format* format = byContent(bytes);
  if (!format) {
    const std::string extension = lower(file.extension().string());
    for (const Format& f : kFormats)
      if (extension == f.extension || (f.extension == ".usd" && extension.starts_with(".usd")))
        format = &f;
  }
  if (!format) return std::nullopt;  // the JSON parser's message names what it read
  return "is " + std::string(format->name) +
         ", not glTF 2.0: locshade reads .gltf and .glb files only; " +
         std::string(format->convert) + ", and pass the .glb";
}

}  // namespace locshade::scene::detail
