#pragma once
// Which golden folder a run's folder is checked against: replay output
// folders (frame.NNNN.png + report.json, replay/replay.h) found under the
// golden and run roots, paired by their path below the root, with every
// check that makes a comparison meaningful done before any pixel is read.
//
// Layout: a root is one replay output folder, or a tree of them (one per
// shot: goldens/sh010/, goldens/sh020/ ...). A shot's `--view classes`
// frames, where kept, are a replay into its subfolder `classes/`.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace locshade::compare {

// One replay output folder, as its report.json and its frame files say.
struct FrameFolder {
  std::filesystem::path dir;
  // report.json "device": name ("llvmpipe (LLVM 15.0.6, 256 bits)"),
  // driver and driver_info ("llvmpipe", "Mesa 22.3.6 (LLVM 15.0.6)").
  std::string deviceName, driver, driverInfo;
  std::string strokes, scene;  // report.json "inputs": the paths as given
  std::string strokesSha256, sceneSha256;
  std::uint32_t width = 0, height = 0;
  std::string view, format, background;  // report.json "identity"
  nlohmann::json identity;
  std::map<int, std::filesystem::path> frames;  // frame number -> frame file
  double replayMs = 0.0;                        // report.json totals.total_ms (0 if absent)

  // "llvmpipe (LLVM 15.0.6, 256 bits), llvmpipe Mesa 22.3.6 (LLVM 15.0.6)":
  // what must match for the same-driver thresholds.
  std::string deviceText() const;
};

// Reads dir/report.json (any report_format with "identity", 2 and later)
// and lists dir's frame files. Throws locshade::Error (InvalidInput) naming
// the report and the field when it is missing or malformed.
FrameFolder readFrameFolder(const std::filesystem::path& dir);

struct Shot {
  // The path below the roots ("sh010", "sh010/closeup"), or "." for a root
  // that is itself a replay output folder.
  std::filesystem::path relative;
  std::string name;  // relative as text, or the root folder's own name for "."
  FrameFolder golden, run;
  std::optional<FrameFolder> goldenClasses, runClasses;  // SHOT/classes/, where kept
  std::vector<std::string> notes;  // what was found and left aside (run classes without goldens)
};

// Every shot under goldenRoot with its run under runRoot. Refused (throws
// locshade::Error, InvalidInput, the message naming both folders and what
// differs): no report.json in or under goldenRoot; a golden shot with no
// run folder, or a run shot with no golden; golden and run of different
// shots (another stroke log file name); different settings (size, view,
// background, up axis, edit settings); frames in one and not the other
// (missing or foreign frames); frames that are not PNG; golden classes
// without the run's, or of frames the shot does not have; and, with
// requireClasses, a shot without classes.
// A changed log or scene (same name, other SHA-256) is not refused: the
// comparison says so (compare.h).
std::vector<Shot> pairShots(const std::filesystem::path& goldenRoot,
                            const std::filesystem::path& runRoot, bool requireClasses);

}  // namespace locshade::compare
