#pragma once
// What an earlier run left in a replay's output folder, and what to do with
// it (replay::runReplay): frames this run will not write are another run's.
// Those of the same shot (another chunk of a render-farm split into the same
// folder) stay; those of another shot are removed with --overwrite and
// refused otherwise, so a report never sits beside frames it does not
// describe.
#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace locshade::replay {

// "frame.0042.png" / "frame.12345.exr": a frame this tool writes.
bool isFrameFileName(std::string_view name);

// The report of a chunk of a render-farm split (--chunk) is named by its
// range, so chunks writing one folder on shared storage never write the same
// file: "report.0000-0049.json" (frames 0-49; 4 digits, more when needed),
// "report.0007.json" (one frame), "report.0000-0098-step2.json" (A-B:2).
std::string chunkReportFileName(int first, int last, int step);
// Whether `name` is such a chunk report's name.
bool isChunkReportFileName(std::string_view name);
// report.json or a chunk report: a report this tool writes.
bool isReportFileName(std::string_view name);

struct FolderCheck {
  std::vector<std::filesystem::path> kept;     // frames of the same shot, left in place
  std::vector<std::filesystem::path> removed;  // frames of another shot, removed (overwrite)
};

// dir: the output folder (may not exist). willWrite: the frame file names
// this run writes. identity: what makes two runs the same shot (report.json
// "identity"), compared with dir/report.json's. With overwrite, another
// shot's frames are removed; without, they are refused: throws
// locshade::Error (Kind::InvalidInput) naming the folder, a few of the
// frames and --overwrite. Failing to remove one throws Kind::Runtime.
FolderCheck checkOutputFolder(const std::filesystem::path& dir,
                              const std::set<std::string>& willWrite,
                              const nlohmann::json& identity, bool overwrite);

}  // namespace locshade::replay
