#include "compare/compare.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iterator>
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

std::vector<std::uint8_t> readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + path.string(), Error::Kind::Runtime);
  std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                  std::istreambuf_iterator<char>()};
  if (in.bad()) throw Error("cannot read " + path.string(), Error::Kind::Runtime);
  return bytes;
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

// One frame pair's files: byte-identical (headers checked) or decoded.
struct Pair {
  bool identical = false;
  io::Rgba8Image golden, run;
};

Pair readPair(const FrameFolder& goldenFolder, const fs::path& goldenFile,
              const FrameFolder& runFolder, const fs::path& runFile) {
  const std::vector<std::uint8_t> g = readBytes(goldenFile), r = readBytes(runFile);
  Pair pair;
  if (g == r) {
    const io::PngSize size = io::pngSize(g, goldenFile.string());
    checkSize(size.width, size.height, goldenFolder, goldenFile);
    pair.identical = true;
    return pair;
  }
  pair.golden = decodeFrame(g, goldenFolder, goldenFile);
  pair.run = decodeFrame(r, runFolder, runFile);
  return pair;
}

// The shot's toon and classes folders: a shot of --view classes is its own
// classes.
const FrameFolder* goldenClassesOf(const Shot& shot) {
  if (shot.golden.view == "classes") return &shot.golden;
  return shot.goldenClasses ? &*shot.goldenClasses : nullptr;
}
const FrameFolder* runClassesOf(const Shot& shot) {
  if (shot.run.view == "classes") return &shot.run;
  return shot.runClasses ? &*shot.runClasses : nullptr;
}

FrameResult measureFrame(const Shot& shot, int frame, const Thresholds& thresholds) {
  const Clock::time_point start = Clock::now();
  FrameResult f;
  f.frame = frame;
  f.golden = shot.golden.frames.at(frame);
  f.run = shot.run.frames.at(frame);
  const bool classesView = shot.golden.view == "classes";
  const Pair pair = readPair(shot.golden, f.golden, shot.run, f.run);
  f.identical = pair.identical;
  f.pixels.pixels = std::uint64_t{shot.golden.width} * shot.golden.height;
  const Background background = parseBackground(shot.golden.background);
  if (!pair.identical) f.pixels = measurePixels(pair.golden.view(), pair.run.view(), background);
  if (classesView) {
    f.classes = pair.identical ? ClassMeasures{}
                               : measureClasses(pair.golden.view(), pair.run.view(), background);
    f.classesIdentical = pair.identical;
  } else if (const FrameFolder* gc = goldenClassesOf(shot); gc && gc->frames.count(frame)) {
    const FrameFolder& rc = *runClassesOf(shot);
    const Pair classes = readPair(*gc, gc->frames.at(frame), rc, rc.frames.at(frame));
    f.classesIdentical = classes.identical;
    f.classes = classes.identical ? ClassMeasures{}
                                  : measureClasses(classes.golden.view(), classes.run.view(),
                                                   parseBackground(gc->background));
  }
  f.verdict = judge(f.pixels, f.classes ? &*f.classes : nullptr, thresholds);
  f.ms = msSince(start);
  return f;
}

// golden | run | difference, and the same of the classes where compared,
// cropped to what is covered in any of them (heatmap.h, coveredBox).
void writeDiffImage(const Shot& shot, const FrameResult& f, const Thresholds& thresholds) {
  constexpr std::uint32_t kPad = 8;
  const bool classesView = shot.golden.view == "classes";
  const Background background = parseBackground(shot.golden.background);
  std::vector<io::Rgba8Image> full;  // golden, run, then golden and run classes
  full.push_back(decodeFrame(readBytes(f.golden), shot.golden, f.golden));
  full.push_back(decodeFrame(readBytes(f.run), shot.run, f.run));
  const FrameFolder* goldenClasses = goldenClassesOf(shot);
  const bool withClasses = !classesView && goldenClasses && goldenClasses->frames.count(f.frame);
  if (withClasses) {
    const FrameFolder& runClasses = *runClassesOf(shot);
    const fs::path gp = goldenClasses->frames.at(f.frame), rp = runClasses.frames.at(f.frame);
    full.push_back(decodeFrame(readBytes(gp), *goldenClasses, gp));
    full.push_back(decodeFrame(readBytes(rp), runClasses, rp));
  }
  // Each image's covered pixels by its own background, boxed together.
  Box box =
      coveredBox(std::vector<io::ImageView>{full[0].view(), full[1].view()}, background, kPad);
  if (withClasses) {
    const Box c = coveredBox(std::vector<io::ImageView>{full[2].view(), full[3].view()},
                             parseBackground(goldenClasses->background), kPad);
    const std::uint32_t x1 = std::max(box.x + box.width, c.x + c.width);
    const std::uint32_t y1 = std::max(box.y + box.height, c.y + c.height);
    box.x = std::min(box.x, c.x);
    box.y = std::min(box.y, c.y);
    box.width = x1 - box.x;
    box.height = y1 - box.y;
  }
  std::vector<io::Rgba8Image> panels;
  for (const io::Rgba8Image& image : full) panels.push_back(crop(image.view(), box));
  const io::Rgba8Image heat =
      classesView ? classChanges(panels[0].view(), panels[1].view(), background)
                  : differenceHeat(panels[0].view(), panels[1].view(), thresholds.tolerance);
  const std::vector<io::ImageView> top{panels[0].view(), panels[1].view(), heat.view()};
  io::Rgba8Image changes;
  std::vector<io::ImageView> bottom;
  if (withClasses) {
    changes = classChanges(panels[2].view(), panels[3].view(),
                           parseBackground(goldenClasses->background));
    bottom = {panels[2].view(), panels[3].view(), changes.view()};
  }
  std::vector<std::span<const io::ImageView>> rows{top};
  if (withClasses) rows.push_back(bottom);
  const io::Rgba8Image image = tile(rows);
  fs::create_directories(f.diffImage.parent_path());
  io::writeImage(f.diffImage, image.view());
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

}  // namespace

CompareResult compareRuns(const CompareOptions& options) {
  const Clock::time_point start = Clock::now();
  checkOptions(options);
  const std::vector<Shot> shots = pairShots(options.golden, options.run, options.requireClasses);
  CompareResult result;
  struct Job {
    std::size_t shot;
    int frame;
  };
  std::vector<Job> jobs;
  for (std::size_t i = 0; i < shots.size(); ++i) {
    result.shots.push_back(startShot(shots[i], options));
    for (const auto& [frame, path] : shots[i].golden.frames) jobs.push_back({i, frame});
    result.shots.back().frames.resize(shots[i].golden.frames.size());
  }
  // Measure every frame before writing anything: bad input is refused
  // with nothing written.
  std::vector<std::size_t> slot(jobs.size());
  for (std::size_t j = 0, k = 0; j < jobs.size(); ++j, ++k) {
    if (j && jobs[j].shot != jobs[j - 1].shot) k = 0;
    slot[j] = k;
  }
  const unsigned threads = threadCount(options);
  parallelFor(jobs.size(), threads, [&](std::size_t j) {
    ShotResult& s = result.shots[jobs[j].shot];
    s.frames[slot[j]] = measureFrame(shots[jobs[j].shot], jobs[j].frame, s.thresholds);
  });

  fs::create_directories(options.out);
  result.removedStale = removeStaleDiffImages(options.out);
  std::vector<std::pair<std::size_t, std::size_t>> failing;
  for (std::size_t i = 0; i < result.shots.size(); ++i)
    for (std::size_t k = 0; k < result.shots[i].frames.size(); ++k)
      if (!result.shots[i].frames[k].verdict.pass) {
        FrameResult& f = result.shots[i].frames[k];
        f.diffImage = diffImagePath(options.out, shots[i], f.frame);
        failing.emplace_back(i, k);
      }
  parallelFor(failing.size(), threads, [&](std::size_t j) {
    const auto [i, k] = failing[j];
    writeDiffImage(shots[i], result.shots[i].frames[k], result.shots[i].thresholds);
  });
  for (const auto& [i, k] : failing) result.outputs.push_back(result.shots[i].frames[k].diffImage);

  result.junit = options.out / "junit.xml";
  result.summary = options.out / "summary.json";
  result.outputs.push_back(result.junit);
  result.outputs.push_back(result.summary);
  result.ms = msSince(start);
  writeReports(result, options);
  return result;
}

}  // namespace locshade::compare
