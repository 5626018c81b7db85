#pragma once
// Internal to scene::load: reading files, and the file-system callbacks that
// keep tinygltf inside the asset's folder (it would otherwise follow "../",
// absolute paths and symlinks anywhere, and also looks in ".").
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <tiny_gltf.h>

namespace locshade::scene::detail {

// Reads the whole of `path` if it is a regular file of at most `cap` bytes.
// With followLinks false a symlink as last component is refused. On failure
// returns false and sets `why`.
bool readRegularFile(const std::filesystem::path& path, std::uint64_t cap, bool followLinks,
                     std::vector<unsigned char>& out, std::string& why);

// The folder external URIs must resolve into.
struct FileGate {
  std::filesystem::path folder;       // canonical asset folder; empty: refuse every URI
  std::string baseDir;                // folder with a trailing '/', tinygltf's base_dir ("")
  std::vector<std::string> refusals;  // "refused '<uri>': <why>", one per refusal
};

// A gate for the folder holding `file` (the folder must exist).
FileGate makeGate(const std::filesystem::path& file);
// A gate for `folder` (which must exist); an empty folder gives a gate that
// refuses every URI.
FileGate makeFolderGate(const std::filesystem::path& folder);

// tinygltf callbacks bound to `gate` (which must outlive the load): FileExists
// and ReadWholeFile accept only contained regular files under kMaxFileBytes,
// ExpandFilePath is the identity, WriteWholeFile always fails.
tinygltf::FsCallbacks gateCallbacks(FileGate& gate);

}  // namespace locshade::scene::detail
