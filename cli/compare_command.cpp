// `locshade-replay compare GOLDEN_DIR RUN_DIR`: parses arguments into
// CompareOptions, compares, prints. Nothing here measures or decides.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "commands.h"
#include "common.h"
#include "compare/compare.h"
#include "compare/reports.h"

namespace locshade::cli {
namespace {

// Some frame differs beyond the thresholds: distinct from invalid input (2)
// and from other failures (1), so a CI job can tell a regression from a
// broken setup.
constexpr int kExitDiffers = 3;

// Every example runs as written from a clone, in this order (a test runs
// them: tests/cli_compare_test.cpp).
const char* kCompareExamples = R"(Examples (from a clone of the repository, in this order):
  Goldens: frames of the sample walk cycle and their lit / shade / highlight classes:
    locshade-replay strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf --frames 0-48:12 --size 640x360 -o goldens/cesiumman
    locshade-replay strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf --frames 0-48:12 --size 640x360 --view classes -o goldens/cesiumman/classes
  A run to check, made the same way, into run/:
    locshade-replay strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf --frames 0-48:12 --size 640x360 -o run/cesiumman
    locshade-replay strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf --frames 0-48:12 --size 640x360 --view classes -o run/cesiumman/classes
  Compare them (reports and diff images into ./locshade-compare):
    locshade-replay compare goldens run

Folders: GOLDEN_DIR and RUN_DIR are replay output folders (frame.NNNN.png + report.json), or
trees of them paired by path (goldens/sh010 with run/sh010); a shot's --view classes frames
are a replay into its classes/ subfolder (scripts/replay-shots.sh makes both). Outputs:
OUT/junit.xml (a test case per frame), OUT/summary.json, and per failing frame
OUT/SHOT/diff.NNNN.png (golden | run | difference | class changes).
Thresholds: on the goldens' driver (report.json device): --tolerance 1, --max-changed 0.005,
--max-class-changed 0.005; on another driver: 2, 1, 0.5 (docs/ci.md: the noise they come from).
Exit codes: 0 every frame passes, 3 some frame differs, 2 invalid input (a missing or foreign
frame, a size mismatch, golden and run of different shots, another driver with --strict),
1 other failure.)";

// The frames that failed, by shot: "cesiumman: 12, 24; lee: 0".
std::string failedFrames(const compare::CompareResult& r) {
  std::string text;
  for (const compare::ShotResult& s : r.shots) {
    if (!s.failed()) continue;
    std::string frames;
    std::size_t listed = 0;
    for (const compare::FrameResult& f : s.frames) {
      if (f.verdict.pass) continue;
      if (++listed > 6) {
        frames += ", ...";
        break;
      }
      frames += (frames.empty() ? "" : ", ") + std::to_string(f.frame);
    }
    text += (text.empty() ? "" : "; ") + s.name + ": " + frames;
  }
  return text;
}

// GitHub Actions shows "::error ..." lines of a step's output as
// annotations, with no plug-in (its workflow commands).
void printGithubAnnotation(const compare::ShotResult& s, const compare::FrameResult& f) {
  std::string message;
  for (const std::string& reason : f.verdict.reasons)
    message += (message.empty() ? "" : "; ") + reason;
  message += " (diff image " + f.diffImage.string() + ")";
  std::string escaped;
  for (char c : message) {
    if (c == '%')
      escaped += "%25";
    else if (c == '\n')
      escaped += "%0A";
    else if (c == '\r')
      escaped += "%0D";
    else
      escaped += c;
  }
  std::printf("::error title=%s frame %d::%s\n", s.name.c_str(), f.frame, escaped.c_str());
}

void printDetails(const compare::CompareResult& r) {
  const char* github = std::getenv("GITHUB_ACTIONS");
  const bool annotate = github && std::strcmp(github, "true") == 0;
  for (const compare::ShotResult& s : r.shots) {
    for (const std::string& note : s.notes)
      std::printf("note: %s: %s\n", s.name.c_str(), note.c_str());
    for (const compare::FrameResult& f : s.frames) {
      if (f.verdict.pass) continue;
      std::printf("FAIL %s frame %d: %s\n  %s\n  diff image %s\n", s.name.c_str(), f.frame,
                  f.verdict.reasons.empty() ? "" : f.verdict.reasons.front().c_str(),
                  compare::measuresLine(f, s.thresholds).c_str(), f.diffImage.string().c_str());
      for (std::size_t i = 1; i < f.verdict.reasons.size(); ++i)
        std::printf("  also: %s\n", f.verdict.reasons[i].c_str());
      if (annotate) printGithubAnnotation(s, f);
    }
  }
  std::fflush(stdout);
}

void printSummary(const compare::CompareResult& r, const compare::CompareOptions& o) {
  char timing[96];
  std::snprintf(timing, sizeof timing, "%.2f s (the replays compared took %.2f s)", r.ms / 1000.0,
                [&] {
                  double ms = 0.0;
                  for (const compare::ShotResult& s : r.shots) ms += s.replayMs;
                  return ms / 1000.0;
                }());
  if (r.failed() == 0)
    std::fprintf(stderr,
                 "locshade-replay compare: all %zu frame(s) of %zu shot(s) match the goldens in "
                 "%s; reports in %s\n",
                 r.frames(), r.shots.size(), timing, o.out.string().c_str());
  else
    std::fprintf(stderr,
                 "locshade-replay compare: %zu of %zu frame(s) differ from the goldens (%s) in %s; "
                 "diff images and reports in %s\n",
                 r.failed(), r.frames(), failedFrames(r).c_str(), timing, o.out.string().c_str());
}

}  // namespace

int runCompareCommand(int argc, char** argv) {
  CLI::App app{
      "locshade-replay compare: checks a run's frames against goldens made by an earlier replay "
      "(CI image diffs).\nPer frame: the share of covered pixels whose lit / shade / highlight "
      "class changed (where\n--view classes frames are kept), the share beyond a tolerance, the "
      "largest channel difference\nand PSNR; a diff image per failing frame; JUnit XML and a "
      "JSON summary for CI systems.",
      "locshade-replay compare"};
  app.footer(kCompareExamples);
  compare::CompareOptions options;
  std::string golden, run, attachmentBase;
  int tolerance = 0;
  double maxChanged = 0.0, maxClassChanged = 0.0;
  bool quiet = false;
  app.add_option("GOLDEN_DIR", golden, "the goldens: a replay output folder or a tree of them")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("RUN_DIR", run, "the run to check, laid out as the goldens")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("-o,--out", options.out,
                 "folder for junit.xml, summary.json and the diff images (not inside the "
                 "goldens)")
      ->default_str("./locshade-compare");
  app.add_option("--tolerance", tolerance,
                 "levels of 255 a covered pixel's largest channel may differ by and still count "
                 "as unchanged (default 1; another driver: 2)");
  app.add_option("--max-changed", maxChanged,
                 "percent of covered pixels allowed beyond --tolerance (default 0.005; another "
                 "driver: 1)");
  app.add_option("--max-class-changed", maxClassChanged,
                 "percent of covered pixels allowed to change between lit, shade and highlight "
                 "(default 0.005; another driver: 0.5)");
  app.add_flag("--classes", options.requireClasses,
               "require the classes comparison: every shot's goldens must keep --view classes "
               "frames in SHOT/classes/");
  app.add_flag("--strict", options.strict,
               "refuse (exit 2) a run on another driver than the goldens' instead of applying "
               "the cross-driver thresholds");
  app.add_option("--attachment-base", attachmentBase,
                 "write JUnit attachment paths relative to this folder (GitLab: "
                 "\"$CI_PROJECT_DIR\"; default: absolute, as Jenkins reads them)");
  app.add_flag("-q,--quiet", quiet,
               "no notes and no per-frame lines (the summary line still prints)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return handleParseError(app, e);
  }
  return guarded([&] {
    options.golden = golden;
    options.run = run;
    if (app.count("--tolerance")) options.tolerance = tolerance;
    if (app.count("--max-changed")) options.maxBeyondShare = maxChanged / 100.0;
    if (app.count("--max-class-changed")) options.maxClassShare = maxClassChanged / 100.0;
    if (!attachmentBase.empty()) options.attachmentBase = attachmentBase;
    const compare::CompareResult result = compare::compareRuns(options);
    if (!quiet) printDetails(result);
    printSummary(result, options);
    return result.failed() ? kExitDiffers : kExitOk;
  });
}

}  // namespace locshade::cli
