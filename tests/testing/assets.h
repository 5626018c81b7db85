#pragma once
// Paths of the assets the tests read: only what the repository holds.
#include <filesystem>
#include <string>

namespace locshade::testing {

// Root of the source tree (compiled in by CMake).
std::filesystem::path sourceDir();
// A bundled asset, e.g. asset("CesiumMan/CesiumMan.gltf") -> <src>/assets/CesiumMan/...
std::filesystem::path asset(const std::string& relative);
// The whole file, as bytes (empty when it cannot be read).
std::string readFile(const std::filesystem::path& path);
// A fresh, empty temporary directory unique to the running test.
std::filesystem::path tempDir();

}  // namespace locshade::testing
