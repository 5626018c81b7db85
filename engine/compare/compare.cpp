#include "compare/compare.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "compare/heatmap.h"
#include "compare/reports.h"
#include "error.h"
#include "io/image.h"
#include "io/png_read.h"

namespace locshade::compare {
namespace fs = std::filesystem;

std::size_t ShotResult::failed() const {
  return std::size_t(std::count_if(frames.begin(), frames.end(),
                                   [](const FrameResult& f) { return !f.verdict.pass; }));
}

std::size_t CompareResult::frames() const {
  std::size_t n = 0;
  for (const ShotResult& s : shots) n += s.frames.size();
  return n;
}

std::size_t CompareResult::failed() const {
  std::size_t n = 0;
  for (const ShotResult& s : shots) n += s.failed();
  return n;
}

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void checkSize(std::uint32_t width, std::uint32_t height, const FrameFolder& folder,
               const fs::path& file) {
  if (width != folder.width || height != folder.height)
    throw Error(file.string() + ": size mismatch: the image is " + std::to_string(width) + "x" +
                std::to_string(height) + ", its report.json says " + std::to_string(folder.width) +
                "x" + std::to_string(folder.height));
}

io::Rgba8Image decodeFrame(const std::vector<std::uint8_t>& bytes, const FrameFolder& folder,
                           const fs::path& file) {
  io::Rgba8Image image = io::decodePng(bytes, file.string());
  checkSize(image.width, image.height, folder, file);
  return image;
}

// One frame pair: its files, byte-identical (headers checked, not decoded)
// or decoded.
struct Pair {
  const FrameFolder* goldenFolder = nullptr;
  const FrameFolder* runFolder = nullptr;
  fs::path goldenFile, runFile;
  bool identical = false;
  io::Rgba8Image golden, run;

  // Decodes an identical pair too (its diff image needs the pixels).
  void decode() {
    if (!golden.pixels.empty()) return;
    golden = decodeFrame(io::readFileBytes(goldenFile), *goldenFolder, goldenFile);
    run = decodeFrame(io::readFileBytes(runFile), *runFolder, runFile);
  }
};

Pair readPair(const FrameFolder& goldenFolder, const FrameFolder& runFolder, int frame) {
  Pair pair{&goldenFolder, &runFolder, goldenFolder.frames.at(frame), runFolder.frames.at(frame)};
  const std::vector<std::uint8_t> g = io::readFileBytes(pair.goldenFile), r = io::readFileBytes(pair.runFile);
  if (g == r) {
    const io::PngSize size = io::pngSize(g, pair.goldenFile.string());
    checkSize(size.width, size.height, goldenFolder, pair.goldenFile);
    pair.identical = true;
    return pair;
  }
  pair.golden = decodeFrame(g, goldenFolder, pair.goldenFile);
  pair.run = decodeFrame(r, runFolder, pair.runFile);
  return pair;
}

// The shot's classes folders: a shot of --view classes is its own classes.
const FrameFolder* goldenClassesOf(const Shot& shot) {
  if (shot.golden.view == "classes") return &shot.golden;
  return shot.goldenClasses ? &*shot.goldenClasses : nullptr;
}
const FrameFolder* runClassesOf(const Shot& shot) {
  if (shot.run.view == "classes") return &shot.run;
  return shot.runClasses ? &*shot.runClasses : nullptr;
}

// golden | run | difference, and the class changes where the classes are a
// separate pair, cropped to what is covered in any of them (heatmap.h,
// grow), written to `path`.
void writeDiffImage(Pair& toon, Pair* classes, const FrameResult& f, bool classesView,
                    const Thresholds& thresholds, const fs::path& path) {
  constexpr std::uint32_t kPad = 8;
  // The covered boxes the measures found; an identical pair was not
  // measured, so its box is looked for here.
  const auto boxOf = [](Pair& pair, const Box& measured) {
    if (!pair.identical) return measured;
    pair.decode();
    return coveredBox(std::vector<io::ImageView>{pair.golden.view(), pair.run.view()},
                      parseBackground(pair.goldenFolder->background));
  };
  Box box = boxOf(toon, classesView && f.classes ? f.classes->coveredBox : f.pixels.coveredBox);
  const Background background = parseBackground(toon.goldenFolder->background);
  Background classesBackground;
  if (classes) {
    box = unite(box, boxOf(*classes, f.classes->coveredBox));
    classesBackground = parseBackground(classes->goldenFolder->background);
  }
  box = grow(box, kPad, toon.golden.width, toon.golden.height);
  const io::Rgba8Image g = crop(toon.golden.view(), box), r = crop(toon.run.view(), box);
  const io::Rgba8Image heat = classesView
                                  ? classChanges(g.view(), r.view(), background)
                                  : differenceHeat(g.view(), r.view(), thresholds.tolerance);
  std::vector<io::ImageView> row{g.view(), r.view(), heat.view()};
  io::Rgba8Image changes;
  if (classes) {
    changes = classChanges(crop(classes->golden.view(), box).view(),
                           crop(classes->run.view(), box).view(), classesBackground);
    row.push_back(changes.view());
  }
  const std::vector<std::span<const io::ImageView>> rows{row};
  const io::Rgba8Image image = tile(rows);
  fs::create_directories(path.parent_path());
  io::writeImage(path, image.view());
}

// Reads and measures one frame (toon, and its classes where kept), judges
// it, and for a failing frame writes its diff image to `staged`.
FrameResult compareFrame(const Shot& shot, int frame, const Thresholds& thresholds,
                         const fs::path& staged) {
  const Clock::time_point start = Clock::now();
  FrameResult f;
  f.frame = frame;
  const bool classesView = shot.golden.view == "classes";
  Pair toon = readPair(shot.golden, shot.run, frame);
  f.golden = toon.goldenFile;
  f.run = toon.runFile;
  f.identical = toon.identical;
  f.pixels.pixels = std::uint64_t{shot.golden.width} * shot.golden.height;
  const Background background = parseBackground(shot.golden.background);
  if (!toon.identical) f.pixels = measurePixels(toon.golden.view(), toon.run.view(), background);
  std::optional<Pair> classes;
  if (classesView) {
    f.classes = toon.identical ? ClassMeasures{}
                               : measureClasses(toon.golden.view(), toon.run.view(), background);
    f.classesIdentical = toon.identical;
  } else if (const FrameFolder* gc = goldenClassesOf(shot); gc && gc->frames.count(frame)) {
    classes = readPair(*gc, *runClassesOf(shot), frame);
    f.classesIdentical = classes->identical;
    f.classes = classes->identical ? ClassMeasures{}
                                   : measureClasses(classes->golden.view(), classes->run.view(),
                                                    parseBackground(gc->background));
  }
  f.verdict = judge(f.pixels, f.classes ? &*f.classes : nullptr, thresholds);
  f.ms = msSince(start);
  if (!f.verdict.pass)
    writeDiffImage(toon, classes ? &*classes : nullptr, f, classesView, thresholds, staged);
  return f;
}

// Runs job(i) for i in [0, n) on up to `threads` threads; rethrows the
// first failure (in job order) once all have stopped.
void parallelFor(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& job) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        job(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads && t < n; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

unsigned threadCount(const CompareOptions& o) {
  if (o.threads) return o.threads;
  return std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
}

void checkOptions(const CompareOptions& o) {
  if (o.tolerance && (*o.tolerance < 0 || *o.tolerance > 255))
    throw Error("--tolerance: expected levels of 255 in 0..255, got " +
                std::to_string(*o.tolerance));
  for (const auto& [name, share] : {std::pair{"--max-changed", o.maxBeyondShare},
                                    std::pair{"--max-class-changed", o.maxClassShare}})
    if (share && !(*share >= 0.0 && *share <= 1.0))
      throw Error(std::string(name) + ": expected a percentage in 0..100, got " +
                  std::to_string(*share * 100.0));
  const fs::path golden = fs::weakly_canonical(fs::absolute(o.golden));
  const fs::path out = fs::weakly_canonical(fs::absolute(o.out));
  if (std::mismatch(golden.begin(), golden.end(), out.begin(), out.end()).first == golden.end())
    throw Error("--out " + o.out.string() + " is inside the goldens " + o.golden.string() +
                ": write the reports and diff images elsewhere");
}

std::string shortSha(const std::string& sha) {
  return sha.substr(0, 12);
}

ShotResult startShot(const Shot& shot, const CompareOptions& o) {
  ShotResult s;
  s.name = shot.name;
  s.goldenDir = shot.golden.dir;
  s.runDir = shot.run.dir;
  s.goldenDevice = shot.golden.deviceText();
  s.runDevice = shot.run.deviceText();
  s.driverDiffers = s.goldenDevice != s.runDevice;
  s.classes = goldenClassesOf(shot) != nullptr;
  s.notes = shot.notes;
  if (s.driverDiffers && o.strict)
    throw Error(shot.name + ": the goldens were rendered on '" + s.goldenDevice +
                "', this run on '" + s.runDevice +
                "': refused under --strict (make the goldens on this driver, docs/ci.md, or "
                "drop --strict to apply the cross-driver thresholds)");
  s.thresholds = s.driverDiffers ? kCrossDriver : kSameDriver;
  if (o.tolerance) s.thresholds.tolerance = *o.tolerance;
  if (o.maxBeyondShare) s.thresholds.maxBeyondShare = *o.maxBeyondShare;
  if (o.maxClassShare) s.thresholds.maxClassShare = *o.maxClassShare;
  if (s.driverDiffers)
    s.notes.push_back("the goldens were rendered on '" + s.goldenDevice + "', this run on '" +
                      s.runDevice + "': the cross-driver thresholds apply");
  s.strokesChanged = shot.golden.strokesSha256 != shot.run.strokesSha256;
  s.sceneChanged = shot.golden.sceneSha256 != shot.run.sceneSha256;
  if (s.strokesChanged)
    s.notes.push_back("the stroke log changed since the goldens (SHA-256 " +
                      shortSha(shot.golden.strokesSha256) + "... -> " +
                      shortSha(shot.run.strokesSha256) +
                      "...): frames that differ show that edit, not an engine regression");
  if (s.sceneChanged)
    s.notes.push_back(
        "the scene changed since the goldens (" + fs::path(shot.golden.scene).filename().string() +
        " SHA-256 " + shortSha(shot.golden.sceneSha256) + "... -> " +
        fs::path(shot.run.scene).filename().string() + " " + shortSha(shot.run.sceneSha256) +
        "...): frames that differ show that change, not an engine regression");
  s.replayMs = shot.run.replayMs + (shot.runClasses ? shot.runClasses->replayMs : 0.0);
  return s;
}

// "diff.0042.png": the frame's number as its file is named (4 digits, more
// when needed).
fs::path diffImagePath(const fs::path& out, const Shot& shot, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "diff.%04d.png", frame);
  return (shot.relative == "." ? out : out / shot.relative) / name;
}

// Diff images an earlier compare wrote into `out` (its summary.json
// "diff_images", relative to out): removed so none is left beside reports
// that do not list it. Only names of this scheme inside `out` are touched.
std::size_t removeStaleDiffImages(const fs::path& out) {
  std::ifstream in(out / "summary.json", std::ios::binary);
  if (!in) return 0;
  const nlohmann::json old = nlohmann::json::parse(in, nullptr, false);
  if (!old.is_object() || !old.contains("locshade_compare") || !old.contains("diff_images") ||
      !old["diff_images"].is_array())
    return 0;
  std::size_t removed = 0;
  for (const nlohmann::json& entry : old["diff_images"]) {
    if (!entry.is_string()) continue;
    const fs::path relative = fs::path(entry.get<std::string>()).lexically_normal();
    const std::string name = relative.filename().string();
    if (relative.is_absolute() || relative.empty() || *relative.begin() == ".." ||
        !name.starts_with("diff.") || !name.ends_with(".png"))
      continue;
    std::error_code ec;
    if (fs::remove(out / relative, ec)) ++removed;
  }
  return removed;
}

// Staging folders of compares that were killed: ".tmp-compare-PID" whose
// process is gone (another compare running into the same folder keeps its).
constexpr const char* kStagingPrefix = ".tmp-compare-";

void removeStaleStaging(const fs::path& out) {
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(out, ec)) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with(kStagingPrefix)) continue;
    const std::string digits = name.substr(std::string_view(kStagingPrefix).size());
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove_all(entry.path(), ignored);
    }
  }
}

}  // namespace

CompareResult compareRuns(const CompareOptions& options) {
  const Clock::time_point start = Clock::now();
  checkOptions(options);
  const std::vector<Shot> shots = pairShots(options.golden, options.run, options.requireClasses);
  CompareResult result;
  struct Job {
    std::size_t shot, slot;
    int frame;
  };
  std::vector<Job> jobs;
  for (std::size_t i = 0; i < shots.size(); ++i) {
    result.shots.push_back(startShot(shots[i], options));
    for (const auto& [frame, path] : shots[i].golden.frames) jobs.push_back({i, 0, frame});
    result.shots.back().frames.resize(shots[i].golden.frames.size());
  }
  for (std::size_t j = 0, k = 0; j < jobs.size(); ++j, ++k) {
    if (j && jobs[j].shot != jobs[j - 1].shot) k = 0;
    jobs[j].slot = k;
  }
  // Diff images go to a staging folder inside `out` as frames are
  // measured, and into place only once every frame has been read: bad input
  // found on the way leaves nothing behind.
  const bool outExisted = fs::exists(options.out);
  removeStaleStaging(options.out);
  const fs::path staging = options.out / (kStagingPrefix + std::to_string(::getpid()));
  const auto staged = [&](const Job& job) {
    return diffImagePath(staging, shots[job.shot], job.frame);
  };
  try {
    parallelFor(jobs.size(), threadCount(options), [&](std::size_t j) {
      ShotResult& s = result.shots[jobs[j].shot];
      s.frames[jobs[j].slot] =
          compareFrame(shots[jobs[j].shot], jobs[j].frame, s.thresholds, staged(jobs[j]));
    });
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staging, ec);
    if (!outExisted) fs::remove(options.out, ec);  // only if empty
    throw;
  }

  fs::create_directories(options.out);
  result.removedStale = removeStaleDiffImages(options.out);
  for (const Job& job : jobs) {
    FrameResult& f = result.shots[job.shot].frames[job.slot];
    if (f.verdict.pass) continue;
    f.diffImage = diffImagePath(options.out, shots[job.shot], job.frame);
    fs::create_directories(f.diffImage.parent_path());
    fs::rename(staged(job), f.diffImage);
    result.outputs.push_back(f.diffImage);
  }
  std::error_code ec;
  fs::remove_all(staging, ec);
  result.junit = options.out / "junit.xml";
  result.summary = options.out / "summary.json";
  result.outputs.push_back(result.junit);
  result.outputs.push_back(result.summary);
  result.ms = msSince(start);
  writeReports(result, options);
  return result;
}

}  // namespace locshade::compare
