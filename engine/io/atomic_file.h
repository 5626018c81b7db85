#pragma once
// Nothing half-written: every output is written to a temporary file beside
// its destination and renamed over it only once complete, so a failed or
// killed run never leaves a truncated file behind.
#include <cstddef>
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

// Removes what killed runs left in `dir`: temporaries ".tmp-PID-N-NAME" of
// this scheme whose NAME satisfies isOutput and whose PID is no live process
// on this machine, or is this process (call it before writing any output).
// A live run's temporaries (another chunk writing the same folder) are kept.
// Returns how many files were removed; failures to remove are ignored.
std::size_t removeStaleTemporaries(const std::filesystem::path& dir,
                                   const std::function<bool(std::string_view name)>& isOutput);

}  // namespace locshade::io
