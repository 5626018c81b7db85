#pragma once
// Files that are not glTF, told apart before the JSON parser sees them, so
// that an OBJ (or FBX, STL, PLY, ...) gets a message that says what it is
// and how to convert it instead of a JSON parse error about its first byte.
#include <filesystem>
#include <optional>
#include <span>
#include <string>

namespace locshade::scene::detail {

// "a Wavefront OBJ file" and how to make a .glb of it, when `bytes` (the
// file's first bytes, or all of them) or `file`'s extension say it is
// another 3D format; nullopt when it may be glTF (JSON or GLB).
std::optional<std::string> otherFormatProblem(std::span<const unsigned char> bytes,
                                              const std::filesystem::path& file);

}  // namespace locshade::scene::detail
