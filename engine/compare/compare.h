#pragma once
// locshade-replay compare's engine entry point: a run's frames against
// goldens made by an earlier replay (compare/shots.h pairs the folders),
// measured (compare/measures.h), judged (compare/thresholds.h), with a
// diff image per failing frame (compare/heatmap.h) and the reports CI
// systems read (compare/reports.h). The engine never prints or exits: the
// CLI prints the notes and the result and picks the exit code.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "compare/measures.h"
#include "compare/shots.h"
#include "compare/thresholds.h"

namespace locshade::compare {

struct CompareOptions {
  std::filesystem::path golden;  // a replay output folder, or a tree of them
  std::filesystem::path run;     // the same layout, from the run to check
  // Reports (junit.xml, summary.json) and diff images (SHOT/diff.NNNN.png).
  // Must not be inside the goldens.
  std::filesystem::path out = "locshade-compare";
  // Each set overrides that threshold for both the same-driver and the
  // cross-driver defaults (thresholds.h).
  std::optional<int> tolerance;
  std::optional<double> maxBeyondShare, maxClassShare;  // shares in [0, 1]
  bool strict = false;          // another driver than the goldens' is refused
  bool requireClasses = false;  // every shot must keep --view classes goldens
  // JUnit attachment paths: absolute (Jenkins' junit-attachments), or
  // relative to this folder (GitLab resolves them against $CI_PROJECT_DIR).
  std::optional<std::filesystem::path> attachmentBase;
  unsigned threads = 0;  // frames compared at once; 0: one per core, at most 8
};

struct FrameResult {
  int frame = 0;
  std::filesystem::path golden, run;  // the frame files
  // The two files are byte for byte the same: equal pixels, not decoded
  // (only their PNG headers are checked), so `pixels` holds no counts.
  bool identical = false;
  PixelMeasures pixels;
  std::optional<ClassMeasures> classes;  // where the shot's classes are compared
  bool classesIdentical = false;
  Verdict verdict;
  std::filesystem::path diffImage;  // written for a failing frame
  double ms = 0.0;                  // reading and measuring (not the diff image)
};

struct ShotResult {
  std::string name;
  std::filesystem::path goldenDir, runDir;
  std::string goldenDevice, runDevice;                // FrameFolder::deviceText
  bool driverDiffers = false;                         // then the cross-driver thresholds apply
  bool strokesChanged = false, sceneChanged = false;  // SHA-256 differs from the goldens'
  bool classes = false;  // lit / shade / highlight compared (classes/ kept, or a classes view)
  Thresholds thresholds;
  std::vector<std::string> notes;  // driver, inputs, what was left aside
  std::vector<FrameResult> frames;
  double replayMs = 0.0;  // what the run's replays took (their report.json totals)
  std::size_t failed() const;
};

struct CompareResult {
  std::vector<ShotResult> shots;
  std::filesystem::path junit, summary;        // written
  std::vector<std::filesystem::path> outputs;  // every file written, the reports last
  std::size_t removedStale = 0;  // diff images of an earlier compare into `out`, removed
  double ms = 0.0;               // the whole comparison, up to writing the reports
  std::size_t frames() const;
  std::size_t failed() const;
};

// Compares. Bad input (compare/shots.h's refusals, an unreadable or
// malformed PNG, a frame of another size than its report says, another
// driver with `strict`, `out` inside the goldens) throws locshade::Error
// (InvalidInput) before anything is written; failing to write throws
// Kind::Runtime. Frames that differ are not an error: see failed().
CompareResult compareRuns(const CompareOptions& options);

}  // namespace locshade::compare
