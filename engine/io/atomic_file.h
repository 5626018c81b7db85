#pragma once
// Nothing half-written: every output is written to a temporary file beside
// its destination and renamed over it only once complete, so a failed or
// killed run never leaves a truncated file behind.
#include <filesystem>
#include <functional>
#include <string_view>

namespace locshade::io {

// Calls write(tempPath), then renames tempPath to `path` (atomic on POSIX
// within one file system). On any exception the temporary is removed and the
// exception rethrown; `path` is then untouched.
void writeAtomically(const std::filesystem::path& path,
                     const std::function<void(const std::filesystem::path& temp)>& write);

// Writes `bytes` to `path` atomically.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

// The temporary name used for `path`: same folder, so rename stays atomic;
// a ".tmp-" prefix so a leftover from a killed run is recognisable.
std::filesystem::path temporaryPathFor(const std::filesystem::path& path);

}  // namespace locshade::io
