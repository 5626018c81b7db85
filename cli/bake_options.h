#pragma once
// --bake and its settings, shared by the commands that write an export
// (locshade-replay, locshade-replay assemble): one wording, one parse, one
// table of bake kinds (mtoon, face-map).
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "bake/face_map.h"
#include "bake/mtoon.h"

namespace locshade::cli {

struct BakeArguments {
  std::string bake;                // "" or a kind of kBakeKinds
  std::string encoding = "srgb";   // --bake-encoding (mtoon)
  bake::MToonOptions mtoon;        // --bake-frame, --bake-size, --bake-dilation
  std::string face;                // --face (face-map)
  std::string faceFrame;           // --face-frame (face-map)
  std::uint32_t faceBits = 16;     // --face-bits (face-map)
  std::string faceSides = "auto";  // --face-sides (face-map)
};

// What --bake asked for: at most one of them.
struct BakeRequest {
  std::optional<bake::MToonOptions> mtoon;
  std::optional<bake::FaceMapOptions> faceMap;
};

// Adds --bake, --bake-frame, --bake-size, --bake-dilation, --bake-encoding,
// --face, --face-frame, --face-bits, --face-sides.
void addBakeOptions(CLI::App& app, BakeArguments& arguments);

// The bake asked for; throws locshade::Error naming the option for a value
// not allowed or an option of another kind of bake.
BakeRequest bakeFrom(const BakeArguments& arguments);

}  // namespace locshade::cli
