#pragma once
// --bake and its settings, shared by the commands that write an export
// (locshade-replay, locshade-replay assemble): one wording, one parse.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "bake/mtoon.h"

namespace locshade::cli {

struct BakeArguments {
  std::string bake;                 // "" or "mtoon"
  std::string encoding = "linear";  // --bake-encoding
  bake::MToonOptions mtoon;         // --bake-frame, --bake-size, --bake-dilation
};

// Adds --bake, --bake-frame, --bake-size, --bake-dilation, --bake-encoding.
void addBakeOptions(CLI::App& app, BakeArguments& arguments);

// The bake asked for, or nullopt; throws locshade::Error naming the option
// for a value not allowed.
std::optional<bake::MToonOptions> bakeFrom(const BakeArguments& arguments);

}  // namespace locshade::cli
